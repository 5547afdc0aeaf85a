% Leftover tracklets are noise unless they show a hidden object. With the tracker's leftovers
% (abduction_tracker.leftovers), the detections the confident tracking did not use are
% tracked among themselves (track_unsure/1); this module lets such a tracklet be only a false
% detection (noise) or, with beliefs/seen_in_gap, a weak sighting of an
% object in one of its gaps or at its ends (sighting/1): never an object of its own, nor
% linked to a confident one.
% So the leftovers are accounted for in the explanation without changing the confident
% tracks.

%*! unexplained_leftover(L)
Leftover tracklet L is neither noise nor a sighting of an object (forbidden).
*%
unexplained_leftover(L) :- track_unsure(L), not noise(L), not sighting(L).
% (relaxed with persistence when vxp diagnoses an unsatisfiable program)
:- unexplained_leftover(L), not relaxed.
#defined relaxed/0.
#defined track_unsure/1.
#defined noise/1.
#defined sighting/1.
