kestrel: 1
name: uaf
factors: {position: {plugin: position_prior, sigma: 0.1}}
#--- set
factors.position={plugin: position_prior, robust: {loss: huber, scale: 1}}
factors.position.robust.scale=2
factors.position=~
