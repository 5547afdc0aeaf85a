% The frames a hypothesis leaves its object unseen, by cause: a run of k unseen frames costs
% -log P(k | cause), a run that begins after a detected frame and goes on frame by frame, at
% the rates the sequence's own tracks show (vxp.evidence: misses with nobody in front are
% rare and short, occlusions frequent beside others and long). So "missing detections caused
% by an occlusion are more likely to be longer (and therefore have a lower cost)" (the paper).

%*! gap(E,Cause,T1,T2)
Hypothesis E leaves its object unseen strictly between frames T1 and T2 because of Cause.
*%
%*! gap_rate(Cls,Cause,Onset,PerFrame)
For objects of class Cls, a run of k >= 1 frames unseen because of Cause (detector,
occlusion) costs Onset + PerFrame * (k - 1), in 1/10 nat.
*%
%*! gap_class(E,Cls)
Hypothesis E, which leaves an object unseen, is about an object of class Cls.
*%
#defined gap/4.
#defined gap_rate/4.

gap_class(E,K) :- gap(E,_,_,_), explains(E,_,Trk), track_class(Trk,K).
cost(E,gap,W) :- gap(E,C,T1,T2), T2 - T1 > 1, gap_class(E,K), gap_rate(K,C,On,Per),
    W = On + Per*(T2-T1-2), W != 0.

% Between explanations that cost the same, a detector's miss is preferred to an occlusion: it
% claims nothing about another object. At priority -1, below every cost, so it only breaks
% ties, and the enumerated alternatives are the explanations that differ in what they cost.
:~ happens(E), gap(E,occlusion,_,_). [1@-1,E,occlusion]
#defined happens/1.
