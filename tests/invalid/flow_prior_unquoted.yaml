# bad-prior: an unquoted prior in a flow mapping; the comma ends the value at "0~0.1<-0.5".
extends: base/mini.yaml
balance:
  muscles:
    hamstrings: {P0: 0~0.1<-0.5,0.5>, KP: "0.8~0.1<-10,10>", KV: "0.5~0.1<-10,10>"}
