description: People in film scenes - few targets, long occlusions; complex events passing_behind and moving_together over objects.
classes: [person]
example: ../../examples/pets09-movie
modules:
  - core/observations
  - core/hypotheses
  - space/rcc8
  - space/borders
  - space/orientation
  - events/enters
  - events/exits
  - events/missing_det
  - events/occludes
  - events/occludes_ground
  - events/occludes_depth
  - events/appears
  - events/vanishes
  - beliefs/same_object
  - beliefs/continues
  - beliefs/noise
  - beliefs/leftovers
  - beliefs/objects
  - complex/passing_behind
  - complex/moving_together
  - costs/evidence
  - costs/priors
  - costs/gap
  - costs/motion
  - costs/events
  - costs/tracker_prior
constants:
  occlusion_cover: 50  # per cent: an occluder hides at least half the box
  near_factor: 150
  together_min_seconds: 3  # s: a group walks together longer than strangers pass (benchmarks/tune_movies.py)
  together_speed: 35
  together_min_speed: 15
tracker:
  confidence: rank
  min_conf: 0.3
  low_conf: 0.0
  # the detections in a bridged gap that the online tracker missed join it, and the rest of
  # the gap is interpolated
  refill_gaps: 0.3
  hits_to_confirm: 3
  max_lost: 30
abduction_tracker:
  # the detections the tracks leave are tracked too and explained (beliefs/leftovers)
  leftovers: true
facts:
  max_gap: 150
  leftover_links: false  # beliefs/leftovers forbids them
  sample_every: 5
solver:
  max_models: 20
window:
  length: 450
  overlap: 150
