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
  - events/occludes_ground
  - events/occludes_in_turn
  - events/occludes_crossed
  - events/appears
  - events/vanishes
  - beliefs/same_object
  - beliefs/continues
  - beliefs/noise
  - beliefs/leftovers
  - beliefs/seen_in_gap
  - costs/evidence
  - costs/priors
  - costs/gap
  - costs/motion
  - costs/events
  - costs/tracker_prior
# Ten free parameters, chosen by grid searches with leave-one-sequence-out cross-validation:
# tracker.{min_conf, low_conf, gate, hits_to_confirm, max_lost} (benchmarks/tune_tracker.py),
# evidence.{detection_weight, tracker_weight} and facts.{split_gaps, split_encounters, max_links_per_track}
# (benchmarks/tune_cv.py). Every cost is estimated per sequence (vxp.evidence); the other
# values below are definitions, documented where they are declared (docs/tuning.md).
constants:
  occlusion_cover: 50  # per cent: an occluder hides at least half the box
  ground_margin: 5  # per cent of the hidden box's height the occluder's foot may lie above
  cost_in_turn: 1  # 1/10 nat: where one occluder explains a gap, it does, not two
tracker:
  confidence: mixture
  min_conf: 0.5
  low_conf: 0.0
  cost: iou
  gate: 0.8
  low_gate: 0.5
  hits_to_confirm: 4
  max_lost: 60
  write_bridged: true
abduction_tracker:
  # the detections the tracks leave are tracked too: beliefs/leftovers explains them as
  # noise or as sightings of hidden objects (beliefs/seen_in_gap)
  leftovers: true
evidence:
  detection_weight: 0.3
  tracker_weight: 4.0
facts:
  max_gap: 60
  split_gaps: 3
  split_encounters: 0.0
  max_links_per_track: 4
  min_velocity_frames: 6
  occluder_gaps: 10
  occluded_max_gap: 120
  leftover_links: false  # beliefs/leftovers forbids them
solver:
  max_models: 20
window:
  length: 450
  overlap: 150
