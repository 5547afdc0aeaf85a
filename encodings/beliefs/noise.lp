%*! noise(Trk)
Belief: track Trk is a faulty detection (a false positive of the detector); it explains its
own start, end and inner gaps and is dropped from the corrected tracks.
@kind belief
*%
candidate(noise(Trk)) :- track(Trk).
explains(noise(Trk),start,Trk) :- candidate(noise(Trk)).
explains(noise(Trk),end,Trk)   :- candidate(noise(Trk)).
explains(noise(Trk),gap(T),Trk) :- candidate(noise(Trk)), inner_gap(Trk,T,_).
noise(Trk) :- happens(noise(Trk)).

% Since noise(Trk) explains both ends of Trk, the core's "never explained twice" rule already
% keeps a false detection from being linked to anything.

#show noise/1.
