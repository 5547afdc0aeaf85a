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
  - beliefs/continues
  - beliefs/noise
  - costs/events
  - costs/gap
  - costs/motion
  - costs/noise
  - costs/tracker_prior
  - costs/unsure
  - costs/scale
constants:  # chosen by benchmarks/tune_abduction.py (search with leave-one-sequence-out CV;
  # objective MOTA + IDF1 - IDSW/2, with a penalty wherever a sequence does worse than
  # tracking alone)
  occlusion_cover: 50  # an occluder covers at least half the hidden box (a definition, not tuned)
  cost_appears: 40
  cost_vanishes: 30
  cost_enters: 10
  cost_exits: 15
  cost_missing_det: 0
  cost_occludes: 0
  gap_detector: 1
  gap_occlusion: 0
  cost_velocity: 25
  cost_size: 0
  cost_position: 0
  cost_untracked: 0
  noise_per_frame: 7
  noise_len_cap: 40
  noise_conf_floor: 100
  keep_conf: 0
  keep_per_frame: 0
  border_margin: 30
  cost_unsure_alone: 100  # used with abduction_tracker.leftovers (the search left it off)
  noise_confirmed: 40
  cost_scale_keep: 10
  scale_tolerance: 200
  cost_scale_noise: 0
  velocity_min_gap: 1
tracker:  # chosen by benchmarks/tune_tracker.py (grid search, leave-one-sequence-out CV)
  confidence: mixture
  min_conf: 0.8
  low_conf: 0.1
  cost: iou
  gate: 0.9
  low_gate: 0.5
  hits_to_confirm: 4
  max_lost: 60
  write_bridged: true
abduction_tracker:
  confidence: mixture
  min_conf: 0.9
  max_lost: 60
facts:
  max_gap: 100
  link_gate: 1.0
  split_gaps: 3
  split_encounters: 0.0
  max_links_per_track: 4
solver:
  time_limit: 60
  max_models: 20
window:
  length: 300
  overlap: 150
  commit: facts   # or multishot: one clingo Control for all windows (slower, see README)
