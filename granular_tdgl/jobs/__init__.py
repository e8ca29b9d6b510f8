"""Jobs: the kinds of run a scene can ask for (:mod:`.job`) and the one loop that drives them
(:mod:`.driver`): the TDGL run (:mod:`granular_tdgl.run`) and the shearing box
(:mod:`granular_tdgl.box_job`)."""
