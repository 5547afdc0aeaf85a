% Occlusion by two objects: where people cross in a crowd, a hidden person often goes behind
% one and comes out from behind another, or two together hide them where neither covers
% enough alone. events/occludes needs one occluder at both ends of the gap and so calls such
% a gap a detector's miss. This module proposes the occlusion with two occluders; it derives
% occludes/5 with the one the object went behind (so that what reads occlusions reads this
% one too) and names the other in occluded_in_turn/6. Needs events/occludes (its
% occlusion_cover, occludes/5, occluder_ends/7) and the facts' occluder pairs
% (occluder_pair/5, gap_occluder_pair/5, computed since this module reads them).

#const cost_in_turn = 1.  % over an occlusion by one occluder: where one explains a gap, it does

%*! occluded_in_turn(Trk1,Trk2,Trk3,Trk4,T1,T2)
The object of tracks Trk1 and Trk2 is hidden between frames T1 and T2 by the objects of Trk3
and Trk4: Trk1 ends at T1 overlapping Trk3, Trk2 starts at T2 overlapping Trk4 (another
object's track), the tracker follows both over the gap, the hidden box meets one of them at
every frame between, and together they cover at least occlusion_cover per cent of it at some
frame. occludes(Trk1,Trk2,Trk3,T1,T2) holds too. Trk2 continues Trk1; or Trk1 = Trk2 and the
gap lies inside the track (inner_gap/3).
@kind event
@say {who:Trk2} comes out from behind {who:Trk4} at frame {T2} (it went behind {who:Trk3} at frame {T1})
@label then by {who:Trk4}
*%
rcc_query(at(A,T1),at(C,T1)) :- occluder_pair(A,B,C,D,_), track_end(A,T1).
rcc_query(at(B,T2),at(D,T2)) :- occluder_pair(A,B,C,D,_), track_start(B,T2).
candidate(occludes_in_turn(A,B,C,D,T1,T2)) :- occluder_pair(A,B,C,D,P), P >= occlusion_cover,
    link_candidate(A,B), track_end(A,T1), track_start(B,T2), T1 < T2,
    overlaps(at(A,T1),at(C,T1)), overlaps(at(B,T2),at(D,T2)).
explains(occludes_in_turn(A,B,C,D,T1,T2),end,A)   :- candidate(occludes_in_turn(A,B,C,D,T1,T2)), A != B.
explains(occludes_in_turn(A,B,C,D,T1,T2),start,B) :- candidate(occludes_in_turn(A,B,C,D,T1,T2)), A != B.
links(occludes_in_turn(A,B,C,D,T1,T2),A,B)        :- candidate(occludes_in_turn(A,B,C,D,T1,T2)), A != B.
% Inside one track.
rcc_query(at(A,T1),at(C,T1)) :- gap_occluder_pair(A,T1,C,D,_).
rcc_query(at(A,T2),at(D,T2)) :- gap_occluder_pair(A,T1,C,D,_), inner_gap(A,T1,T2).
candidate(occludes_in_turn(A,A,C,D,T1,T2)) :- needs(A,gap(T1)), inner_gap(A,T1,T2),
    gap_occluder_pair(A,T1,C,D,P), P >= occlusion_cover,
    overlaps(at(A,T1),at(C,T1)), overlaps(at(A,T2),at(D,T2)).
explains(occludes_in_turn(A,A,C,D,T1,T2),gap(T1),A) :- candidate(occludes_in_turn(A,A,C,D,T1,T2)).
tie_break(occludes_in_turn(A,A,C,D,T1,T2)) :- candidate(occludes_in_turn(A,A,C,D,T1,T2)).
% An occlusion as any other: its event cost, its frames at the occlusion rate.
kind(occludes_in_turn(A,B,C,D,T1,T2),occludes)  :- candidate(occludes_in_turn(A,B,C,D,T1,T2)).
gap(occludes_in_turn(A,B,C,D,T1,T2),occlusion,T1,T2) :- candidate(occludes_in_turn(A,B,C,D,T1,T2)).
cost(occludes_in_turn(A,B,C,D,T1,T2),in_turn,cost_in_turn) :-
    candidate(occludes_in_turn(A,B,C,D,T1,T2)), cost_in_turn > 0.
occluder_ends(occludes_in_turn(A,B,C,D,T1,T2),A,T1,C,B,T2,D) :-
    candidate(occludes_in_turn(A,B,C,D,T1,T2)).
occluded_in_turn(A,B,C,D,T1,T2) :- happens(occludes_in_turn(A,B,C,D,T1,T2)).
occludes(A,B,C,T1,T2) :- occluded_in_turn(A,B,C,D,T1,T2).
% Both occluders are real objects (events/occludes forbids a noise occluder at T1).
:- occluded_in_turn(_,_,_,D,_,_), noise(D).
#defined noise/1.
#show occluded_in_turn/6.
