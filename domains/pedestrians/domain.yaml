description: Street scenes as in MOTChallenge - people enter and exit at the borders, occlude each other, detectors miss and hallucinate.
classes: [person]
example: ../../examples/TUD-Campus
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
  - beliefs/noise
  - costs/events
  - costs/gap
  - costs/motion
  - costs/noise
  - costs/tracker_prior
constants:
  border_margin: 20
  cost_enters: 10
  cost_exits: 10
  cost_missing_det: 5
  cost_occludes: 5
  cost_appears: 60
  cost_vanishes: 60
  gap_detector: 4
  gap_occlusion: 2
  cost_velocity: 10
  cost_size: 10
  cost_position: 0
  cost_untracked: 0
  noise_per_frame: 6
  noise_len_cap: 40
  noise_conf_floor: 200
tracker:  # chosen by benchmarks/tune_tracker.py (grid search, leave-one-sequence-out CV)
  confidence: rank
  min_conf: 0.5
  low_conf: 0.0
  cost: iou
  gate: 0.8
  low_gate: 0.5
  hits_to_confirm: 3
  max_lost: 60
  write_bridged: true
abduction_tracker:
  min_conf: 0.5
  max_lost: 60
facts:
  max_gap: 60
  link_gate: 1.5
  split_gaps: 0
solver:
  time_limit: 60
  max_models: 20
window:
  length: 300
  overlap: 150
