%*! occludes(Trk1,Trk2,Trk3,T1,T2)
The object of tracks Trk1 and Trk2 is occluded by the object of track Trk3 between frames T1
and T2: Trk1 ends at T1 overlapping Trk3, Trk2 starts at T2 overlapping the occluder, which
the tracker follows from T1 to T2 (in Trk3 and the pieces it continued Trk3 by: occluder_at/3)
and which covers at least occlusion_cover per cent of the hidden box at some frame between.
Trk2 continues Trk1; or Trk1 = Trk2 and the gap lies inside the track, bridged by the
tracker (inner_gap/3).
@kind event
@say {who:Trk1} is occluded by {who:Trk3} from frame {T1} to {T2}
@label occluded by {who:Trk3}
*%
#const occlusion_cover = 0.  % per cent; 0: overlapping at the gap's ends is enough

rcc_query(at(A,T1),at(C,T1)) :- occluder_candidate(A,B,C), track_end(A,T1).
rcc_query(at(B,T2),at(D,T2)) :- occluder_candidate(A,B,C), track_start(B,T2), occluder_at(C,T2,D).
candidate(occludes(A,B,C,T1,T2)) :- occluder_candidate(A,B,C), link_candidate(A,B),
    track_end(A,T1), track_start(B,T2), T1 < T2, occluder_at(C,T2,D),
    overlaps(at(A,T1),at(C,T1)), overlaps(at(B,T2),at(D,T2)), covers_enough(A,B,C).
%*! covers_enough(Trk1,Trk2,Trk3)
The occluder candidate Trk3 covers enough of the gap between Trk1 and Trk2 (occluder_cover/4
is only needed when occlusion_cover > 0).
*%
covers_enough(A,B,C) :- occluder_candidate(A,B,C), occlusion_cover <= 0.
covers_enough(A,B,C) :- occluder_cover(A,B,C,P), P >= occlusion_cover, occlusion_cover > 0.
explains(occludes(A,B,C,T1,T2),end,A)   :- candidate(occludes(A,B,C,T1,T2)), A != B.
explains(occludes(A,B,C,T1,T2),start,B) :- candidate(occludes(A,B,C,T1,T2)), A != B.
links(occludes(A,B,C,T1,T2),A,B)        :- candidate(occludes(A,B,C,T1,T2)), A != B.
% Inside one track (the same preconditions at the gap's two ends).
rcc_query(at(A,T1),at(C,T1)) :- gap_occluder(A,T1,C,_).
rcc_query(at(A,T2),at(D,T2)) :- gap_occluder(A,T1,C,_), inner_gap(A,T1,T2), occluder_at(C,T2,D).
candidate(occludes(A,A,C,T1,T2)) :- needs(A,gap(T1)), inner_gap(A,T1,T2), gap_occluder(A,T1,C,P),
    P >= occlusion_cover, overlaps(at(A,T1),at(C,T1)), occluder_at(C,T2,D),
    overlaps(at(A,T2),at(D,T2)).
explains(occludes(A,A,C,T1,T2),gap(T1),A) :- candidate(occludes(A,A,C,T1,T2)).
tie_break(occludes(A,A,C,T1,T2)) :- candidate(occludes(A,A,C,T1,T2)).
kind(occludes(A,B,C,T1,T2),occludes)    :- candidate(occludes(A,B,C,T1,T2)).
gap(occludes(A,B,C,T1,T2),occlusion,T1,T2) :- candidate(occludes(A,B,C,T1,T2)).
occludes(A,B,C,T1,T2) :- happens(occludes(A,B,C,T1,T2)).
%*! occluder_ends(E,Trk1,T1,Trk3,Trk2,T2,Trk4)
Occlusion hypothesis E hides the object of Trk1 (ending at T1) behind the occluder's track
Trk3 and that of Trk2 (starting at T2) behind Trk4: what spatial checks of occlusions
(events/occludes_ground) compare at the gap's ends, whichever module proposed E. Here Trk4 is
Trk3's piece at T2 (occluder_at/3); events/occludes_in_turn adds its own.
*%
occluder_ends(occludes(A,B,C,T1,T2),A,T1,C,B,T2,D) :- candidate(occludes(A,B,C,T1,T2)),
    occluder_at(C,T2,D).
% The occluder is a real object, at both ends of the gap.
:- occludes(_,_,C,_,_), noise(C).
:- occludes(_,B,C,_,T2), occluder_at(C,T2,D), noise(D).
#defined occluder_at/3.
#show occludes/5.
