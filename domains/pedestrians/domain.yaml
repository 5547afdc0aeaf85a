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
  - costs/events
  - costs/gap
  - costs/motion
  - costs/noise
  - costs/tracker_prior
  - costs/scale
  - costs/heading
constants:  # chosen by benchmarks/tune_abduction.py (search with leave-one-sequence-out CV;
  # objective MOTA + IDF1 - IDSW/2, with a penalty wherever a sequence does worse than
  # tracking alone), then refined with the explanations of simulated scenes scored too
  # (tune_abduction.py --sim 101,102,103 --refine: + 100 x their mean event F1)
  occlusion_cover: 50  # an occluder covers at least half the hidden box (a definition, not tuned)
  cost_appears: 80
  cost_vanishes: 130
  cost_enters: 15
  cost_exits: 15
  # an occlusion's onset costs more than a miss, its frames less: one frame unseen beside an
  # occluder costs 3 either way (costs/gap.lp breaks the tie toward the miss), two or more
  # are an occlusion
  # (tune_abduction.py --sim 101,102,103 --refine --params
  # cost_occludes,cost_missing_det,gap_detector,gap_occlusion; was 0 / 0 / 3 / 2)
  cost_missing_det: 0
  cost_occludes: 2
  gap_detector: 3
  gap_occlusion: 1
  cost_velocity: 45
  velocity_slack: 0  # costs/motion: its default (off), then tune_abduction.py --sim 101,102,103 --refine --params velocity_slack,cost_velocity
  keep_cover: 300  # costs/noise: from its default 0 (off) by tune_abduction.py --sim 101,102,103 --refine --params keep_cover --scan
  cost_size: 30
  cost_position: 20
  cost_untracked: 5
  noise_per_frame: 11
  noise_len_cap: 20
  noise_conf_floor: 200
  keep_conf: 400
  keep_per_frame: 12
  border_margin: 40
  noise_confirmed: 0
  cost_scale_keep: 5
  scale_tolerance: 250
  cost_scale_noise: 1
  velocity_min_gap: 6
  cost_heading: 20  # added later: tune_abduction.py --sim 101,102,103 --refine --params cost_heading
  ground_margin: 5  # events/occludes_ground: its default, then tune_abduction.py --sim 101,102,103 --refine --params ground_margin
  cost_in_turn: 1  # events/occludes_in_turn: tune_abduction.py --sim 101,102,103 --refine --params facts.occluder_pairs,cost_in_turn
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
abduction_tracker:  # chosen by benchmarks/tune_abduction.py, as the constants
  confidence: mixture
  min_conf: 0.9
  max_lost: 15
  hits_to_confirm: 2
  low_conf: 0.1
  # the detections the tracks leave are tracked too and explained as noise or as sightings
  # of hidden objects (beliefs/leftovers, beliefs/seen_in_gap): noise F1 on simulated scenes
  # 0.02 -> 0.85-0.90 (README)
  leftovers: true
  low_lost: 15
facts:
  # rechecked with occlusions in turn (tune_abduction.py --sim 101,102,103 --refine
  # --params facts.max_gap,facts.link_gate): 30 -> 45 and 2.5 -> 1.5
  max_gap: 45
  link_gate: 1.5
  split_gaps: 3
  split_encounters: 0.3
  # cut where a track's boxes jump off its path while another track is seen on it
  # (tune_abduction.py --sim 101,102,103 --refine --params facts.split_jumps --scan
  # --time-limit 8: 0 186.68, 0.2 192.31, 0.25 194.25, 0.3 192.48, 0.35 189.98, 0.4 191.36)
  split_jumps: 0.25
  max_links_per_track: 4
  # fewer observed frames: no velocity fact, so a short track's links pay no velocity change
  # fitted to a few jittered boxes (tune_abduction.py --sim 101,102,103 --refine
  # --params facts.min_velocity_frames)
  min_velocity_frames: 6
  # an occluder may be unseen itself for frames the tracker bridged (people walking together
  # are often missed together): tune_abduction.py --sim 101,102,103 --refine
  # --params facts.occluder_gaps
  occluder_gaps: 10
  # links across longer gaps where an occluder meets the hidden path at every frame
  # (tune_abduction.py --sim 101,102,103 --refine --params facts.occluded_max_gap --scan)
  occluded_max_gap: 120
  # occluder_handover is left off (tune_abduction.py ... --params facts.occluder_handover
  # --scan: every value loses MOT15 and the tuner's scenes; README "Tuning" item 11)
  occluder_pairs: true  # events/occludes_in_turn
  crossed_occluders: true  # events/occludes_crossed
  track_cover: true  # track_cover/2, for costs/noise.lp keep_cover
  leftover_links: false  # beliefs/leftovers forbids them
  # sighting_links (through the leftovers seen in a gap) is left off: it barely moves MOT15
  # and the simulated scenes and doubles the solving time (benchmarks/bench_options.py)
solver:
  time_limit: 60
  max_models: 20
window:
  length: 300
  overlap: 150
