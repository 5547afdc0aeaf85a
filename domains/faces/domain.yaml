description: People and their faces (person and face detections, class in column 8) - faces belong to persons; face evidence links person fragments and vice versa.
classes: [person, face]
example: ../../examples/hamilton-faces
# what vxp solve --video detects with: profile faces too (their recall and precision on the
# hand-checked Hamilton frames: docs/figures.md)
detectors: [hog_people, frontal_face, profile_face]
modules:
  - core/observations
  - core/hypotheses
  - space/rcc8
  - space/borders
  - events/enters
  - events/exits
  - events/missing_det
  - events/occludes
  - events/appears
  - events/vanishes
  - beliefs/same_object
  - beliefs/continues
  - beliefs/noise
  - beliefs/objects
  - beliefs/belongs_to
  - costs/evidence
  - costs/priors
  - costs/gap
  - costs/motion
  - costs/events
  - costs/tracker_prior
constants:
  occlusion_cover: 50  # per cent: an occluder hides at least half the box
  upper_part: 50
  cost_missing_person: 40
  cost_face_unlinked: 15
tracker:
  confidence: rank
  min_conf: 0.3
  low_conf: 0.0
  hits_to_confirm: 3
  max_lost: 30
abduction_tracker:  # benchmarks/tune_faces.py
  hits_to_confirm: 1
  min_conf: 0.1
facts:
  max_gap: 90
  sample_every: 5
  split_parts: true
solver:
  max_models: 20
window:
  length: 450
  overlap: 150
