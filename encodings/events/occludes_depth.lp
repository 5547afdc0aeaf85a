% Occlusion has a direction: the occluder is in front. Two tracks never hide each other at the
% same time (when both are lost where they cross, one of them was missed by the detector).
% Needs events/occludes.

%*! hides_back(E)
Occlusion hypothesis E (the object of Trk1/Trk2 hidden by that of Trk3 from T1 to T2) happens
while an occlusion of Trk3's gap by Trk1 or Trk2 overlaps it in time (forbidden).
*%
hides_back(occludes(A,B,C,T1,T2)) :- happens(occludes(A,B,C,T1,T2)),
    happens(occludes(C,D,X,T3,T4)), T3 < T2, T1 < T4, 1 { X = A; X = B }.
:- hides_back(E).
#defined happens/1.
