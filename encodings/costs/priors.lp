% The prior of each cause of a track's start and end, estimated per sequence (vxp.evidence):
% where its tracks start and end against where detections are, and which way they head there.
% A start is explained by an entry (enters, at the border), a new object seen mid-image
% (appears) or a continuation of another track (a linking hypothesis); an end likewise by
% exits, vanishes or a continuation. A hypothesis of type K explaining the start of Trk costs
% start_prior(Trk,K,W); one linking Trk1 to Trk2 costs the link prior of both sides.

%*! start_prior(Trk,Cause,W)
-log P(Cause | the start of Trk, where it lies and heads) in 1/10 nat; Cause is enters (only
at the border), appears, or link (Trk continues another track).
*%
%*! end_prior(Trk,Cause,W)
-log P(Cause | the end of Trk) in 1/10 nat; Cause is exits (only at the border), vanishes, or
link (another track continues Trk).
*%
#defined start_prior/3.
#defined end_prior/3.

cost(E,prior,W) :- candidate(E), kind(E,K), explains(E,start,Trk), start_prior(Trk,K,W), W != 0.
cost(E,prior,W) :- candidate(E), kind(E,K), explains(E,end,Trk), end_prior(Trk,K,W), W != 0.
cost(E,link_prior,W) :- candidate(E), links(E,A,B), A != B,
    end_prior(A,link,WA), start_prior(B,link,WB), W = WA + WB, W != 0.
