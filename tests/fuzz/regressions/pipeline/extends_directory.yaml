extends: base.yaml
name: x
#--- base
extends: /tmp
