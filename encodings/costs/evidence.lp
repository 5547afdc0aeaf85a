% Noise or real: the evidence of a track's own detections. vxp.evidence weighs each track's
% detections (their P(true | score), from the detector's confidence mixture in this
% sequence, and how well their heights fit the scene's ground plane) into evidence(Trk,W):
% W = log P(detections | a real object) - log P(detections | false responses), in 1/10 nat.
% Believing the track noise costs the evidence for it; keeping it (as an object or as a
% sighting of one) costs the evidence against it. Its starts, ends and gaps then need causes,
% whose costs (costs/priors, costs/gap, costs/motion) are log-probabilities on the same scale.

%*! evidence(Trk,W)
log P(the detections of Trk | a real object) - log P(them | false detections), in 1/10 nat
(positive: Trk more likely shows something real).
*%
#defined evidence/2.
#defined noise/1.

cost(noise(Trk),evidence,W) :- candidate(noise(Trk)), evidence(Trk,W), W > 0.
:~ track(Trk), not noise(Trk), evidence(Trk,W), W < 0. [-W@1,Trk,keep]
