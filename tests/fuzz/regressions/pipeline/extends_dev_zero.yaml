extends: base.yaml
name: x
#--- base
extends: [/dev/zero]
