%*! missing_det(Trk1,Trk2,T1,T2)
The detector missed the object between frames T1 and T2. Either Trk2 continues Trk1 after the
gap (T1 the last frame of Trk1, T2 the first of Trk2), or Trk1 = Trk2 and the gap lies inside
the track, bridged by the tracker (inner_gap/3).
@kind event
@say {who:Trk1} is missed by the detector from frame {T1} to {T2}
@label missed by detector
*%
candidate(missing_det(Trk1,Trk2,T1,T2)) :- link_candidate(Trk1,Trk2),
    track_end(Trk1,T1), track_start(Trk2,T2), T1+1 < T2.
explains(missing_det(A,B,T1,T2),end,A)   :- candidate(missing_det(A,B,T1,T2)), A != B.
explains(missing_det(A,B,T1,T2),start,B) :- candidate(missing_det(A,B,T1,T2)), A != B.
links(missing_det(A,B,T1,T2),A,B)        :- candidate(missing_det(A,B,T1,T2)), A != B.
% Inside one track nothing is linked; the costs only weigh this cause against occlusion.
candidate(missing_det(Trk,Trk,T1,T2)) :- needs(Trk,gap(T1)), inner_gap(Trk,T1,T2).
explains(missing_det(A,A,T1,T2),gap(T1),A) :- candidate(missing_det(A,A,T1,T2)).
tie_break(missing_det(A,A,T1,T2)) :- candidate(missing_det(A,A,T1,T2)).
kind(missing_det(A,B,T1,T2),missing_det) :- candidate(missing_det(A,B,T1,T2)).
%*! gap(E,Cause,T1,T2)
Hypothesis E leaves the object unseen strictly between frames T1 and T2, because of Cause
(occlusion or detector); costs/gap.lp charges per frame and cause.
*%
gap(missing_det(A,B,T1,T2),detector,T1,T2) :- candidate(missing_det(A,B,T1,T2)).
missing_det(A,B,T1,T2) :- happens(missing_det(A,B,T1,T2)).
#show missing_det/4.
