%*! occludes(Trk1,Trk2,Trk3,T1,T2)
The object of tracks Trk1 and Trk2 is occluded by the object of track Trk3 between frames T1
and T2: Trk1 ends at T1 overlapping Trk3, Trk2 starts at T2 overlapping the occluder, which
the tracker follows from T1 to T2 (in Trk3 and the pieces it continued Trk3 by: occluder_at/3)
and which covers at least occlusion_cover per cent of the hidden box at some frame between.
Trk2 continues Trk1; or Trk1 = Trk2 and the gap lies inside the track, bridged by the
tracker (inner_gap/3).
*%
#const occlusion_cover = 0.  % per cent; 0: overlapping at the gap's ends is enough

%*! occluder_at(Trk3,T,Trk4)
The occluder of track Trk3 is seen at frame T in track Trk4: Trk3 itself, or a later piece of
the same tracker track that vxp cut apart (split_tracklets). Across frames the tracker
predicted between two pieces (facts.occluder_gaps), the earlier piece stands for it. The cut
where two people meet is where one hides the other; the occluder is the tracker's track,
whoever abduction says continues its pieces.
*%
%*! occluder_piece(Trk3,Trk4)
Track Trk4 is Trk3 or a later piece of Trk3's tracker track (tracker_link/2).
*%
%*! stands_until(Trk4,E)
Piece Trk4 of an occluder stands for it up to frame E: its end, or the frame before the next
piece of its tracker track starts.
*%
occluder_piece(C,C) :- occluder_query(C,_).  % only occluders some hypothesis asks about
occluder_piece(C,D2) :- occluder_piece(C,D), tracker_link(D,D2).
stands_until(D,E) :- occluder_piece(_,D), track_end(D,E), not tracker_link(D,_).
stands_until(D,S2-1) :- occluder_piece(_,D), tracker_link(D,D2), track_start(D2,S2).
occluder_at(C,T,D) :- occluder_query(C,T), occluder_piece(C,D), track_start(D,S), S <= T,
    stands_until(D,E), T <= E.
%*! occluder_query(Trk3,T)
Some occlusion hypothesis asks where the occluder of Trk3 is at frame T.
*%
occluder_query(C,T2) :- occluder_candidate(A,B,C), track_start(B,T2).
occluder_query(C,T2) :- gap_occluder(A,T1,C,_), inner_gap(A,T1,T2).
#defined tracker_link/2.

rcc_query(at(A,T1),at(C,T1)) :- occluder_candidate(A,B,C), track_end(A,T1).
rcc_query(at(B,T2),at(D,T2)) :- occluder_candidate(A,B,C), track_start(B,T2), occluder_at(C,T2,D).
candidate(occludes(A,B,C,T1,T2)) :- occluder_candidate(A,B,C), link_candidate(A,B),
    track_end(A,T1), track_start(B,T2), T1 < T2,
    track_start(C,S), S <= T1, stands_until(C,E), E >= T1, occluder_at(C,T2,D),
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
% An occluder is a real object.
% the occluder is an object, at both ends of the gap
:- occludes(_,_,C,_,_), noise(C).
:- occludes(_,B,C,_,T2), occluder_at(C,T2,D), noise(D).
#show occludes/5.
