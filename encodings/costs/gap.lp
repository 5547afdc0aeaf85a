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

% Between explanations that cost the same, a detector's miss is preferred to an occlusion: it
% claims nothing about another object. At priority -1, below every cost, so it only breaks
% ties (with the pedestrians constants a single unseen frame beside an occluder costs 3 either
% way), and the enumerated alternatives are the explanations that differ in what they cost.
:~ happens(E), gap(E,occlusion,_,_). [1@-1,E,occlusion]
#defined happens/1.
