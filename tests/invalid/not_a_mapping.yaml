# not-a-mapping: the document is a sequence.
- soleus
- tib_ant
