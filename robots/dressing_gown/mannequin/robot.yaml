name: mannequin
description: >
  The 36-DoF human model from example-robot-data (BSD) as a seated user: no actuated parts; the
  URDF has visual meshes only, kept as geoms. A setup's episode file holds its joints at a pose.
urdf: package://example-robot-data/robots/human_description/robots/human.urdf
keep_visual: true
parts: {}
