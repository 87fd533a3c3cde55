# unknown-muscle: a balance muscle that is not defined.
extends: base/mini.yaml
balance:
  muscles:
    glut_max:
      P0: 0~0.1<-0.5,0.5>
      KP: 0.2~0.1<-10,10>
      KV: 0.7~0.1<-10,10>
