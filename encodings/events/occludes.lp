%*! occludes(Trk1,Trk2,Trk3,T1,T2)
The object of tracks Trk1 and Trk2 is occluded by the object of track Trk3 between frames T1
and T2: Trk1 ends at T1 overlapping Trk3, Trk2 starts at T2 overlapping Trk3, and Trk3 is
visible from T1 to T2. Trk2 continues Trk1.
*%
rcc_query(at(A,T1),at(C,T1)) :- occluder_candidate(A,B,C), track_end(A,T1).
rcc_query(at(B,T2),at(C,T2)) :- occluder_candidate(A,B,C), track_start(B,T2).
candidate(occludes(A,B,C,T1,T2)) :- occluder_candidate(A,B,C), link_candidate(A,B),
    track_end(A,T1), track_start(B,T2), T1 < T2,
    track_start(C,S), S <= T1, track_end(C,E), E >= T2,
    overlaps(at(A,T1),at(C,T1)), overlaps(at(B,T2),at(C,T2)).
explains(occludes(A,B,C,T1,T2),end,A)   :- candidate(occludes(A,B,C,T1,T2)).
explains(occludes(A,B,C,T1,T2),start,B) :- candidate(occludes(A,B,C,T1,T2)).
links(occludes(A,B,C,T1,T2),A,B)        :- candidate(occludes(A,B,C,T1,T2)).
kind(occludes(A,B,C,T1,T2),occludes)    :- candidate(occludes(A,B,C,T1,T2)).
gap(occludes(A,B,C,T1,T2),occlusion,T1,T2) :- candidate(occludes(A,B,C,T1,T2)).
occludes(A,B,C,T1,T2) :- happens(occludes(A,B,C,T1,T2)).
% An occluder is a real object.
:- occludes(_,_,C,_,_), noise(C).
#show occludes/5.
