% Per-frame cost of the frames a linking hypothesis leaves unseen, weighted by the cause:
% occlusions hide objects for long, so their frames are cheaper than a detector's misses.

%*! gap(E,Cause,T1,T2)
Hypothesis E leaves its object unseen strictly between frames T1 and T2 because of Cause.
*%
%*! gap_weight(Cause,W)
Each unseen frame with cause Cause costs W.
*%
#defined gap/4.
#defined gap_weight/2.

#const gap_detector = 4.
#const gap_occlusion = 2.
gap_weight(detector,gap_detector).
gap_weight(occlusion,gap_occlusion).

cost(E,gap,W) :- gap(E,C,T1,T2), gap_weight(C,PW), W = PW*(T2-T1-1), W > 0.
