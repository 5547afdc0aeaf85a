%*! missing_det(Trk1,Trk2,T1,T2)
The detector missed the object of tracks Trk1 and Trk2 between frames T1 (last frame of Trk1)
and T2 (first frame of Trk2); Trk2 continues Trk1 after the gap.
*%
candidate(missing_det(Trk1,Trk2,T1,T2)) :- link_candidate(Trk1,Trk2),
    track_end(Trk1,T1), track_start(Trk2,T2), T1 < T2.
explains(missing_det(A,B,T1,T2),end,A)   :- candidate(missing_det(A,B,T1,T2)).
explains(missing_det(A,B,T1,T2),start,B) :- candidate(missing_det(A,B,T1,T2)).
links(missing_det(A,B,T1,T2),A,B)        :- candidate(missing_det(A,B,T1,T2)).
kind(missing_det(A,B,T1,T2),missing_det) :- candidate(missing_det(A,B,T1,T2)).
%*! gap(E,Cause,T1,T2)
Hypothesis E leaves the object unseen strictly between frames T1 and T2, because of Cause
(occlusion or detector); costs/gap.lp charges per frame and cause.
*%
gap(missing_det(A,B,T1,T2),detector,T1,T2) :- candidate(missing_det(A,B,T1,T2)).
missing_det(A,B,T1,T2) :- happens(missing_det(A,B,T1,T2)).
#show missing_det/4.
