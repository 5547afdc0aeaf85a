% Leftover detections just before a track starts or just after it ends: the object, seen
% weakly as it comes into view or goes out of it (half outside the frame, half hidden). With
% the tracker's leftovers (track_unsure/1), such a tracklet on the track's extrapolated path
% (end_detection/3, from vxp.facts) is that object rather than a false detection; the object
% then enters or exits where it was first or last seen. The twin of beliefs/seen_in_gap for
% the ends of an object instead of its gaps. Needs events/enters and events/exits.

%*! seen_at_end(L,Trk,Side)
Belief: leftover tracklet L shows the object of Trk just before Trk starts (Side = start) or
just after it ends (Side = end), where nothing else continues Trk. L is then neither noise
nor an object of its own; the corrected track begins or ends with L's boxes.
*%
candidate(seen_at_end(L,A,S)) :- end_detection(A,S,L).
explains(seen_at_end(L,A,S),start,L) :- candidate(seen_at_end(L,A,S)).
explains(seen_at_end(L,A,S),end,L)   :- candidate(seen_at_end(L,A,S)).
explains(seen_at_end(L,A,S),gap(T),L) :- candidate(seen_at_end(L,A,S)), inner_gap(L,T,_).
seen_at_end(L,A,S) :- happens(seen_at_end(L,A,S)).
:- seen_at_end(L,A,_), noise(A).
% at an object's first or last track: a sighting between two linked tracks is seen_in_gap's
:- seen_at_end(L,A,start), same_object(_,A).
:- seen_at_end(L,A,end), same_object(A,_).
% A sighting costs one less than calling the leftover noise would (all of noise(L)'s costs):
% so a sighting never makes keeping its track cheaper than dropping it, it only says what the
% leftover is once the track is kept (free, the leftovers near a false track would vouch for
% it: on Venice-2, kept false tracks cost 3 points of MOTA).
cost(seen_at_end(L,A,S),sighting,W-1) :- candidate(seen_at_end(L,A,S)),
    W = #sum { C,K : cost(noise(L),K,C) }, W > 1.
% a sighting between two unlinked tracks could show either: the nearer one is preferred
:~ happens(seen_at_end(L,A,start)), track_end(L,E), track_start(A,T). [T-E@0,L,A,start]
:~ happens(seen_at_end(L,A,end)), track_end(A,E), track_start(L,S). [S-E@0,L,A,end]
sighting(L) :- seen_at_end(L,_,_).

%*! seen_first(Trk,T)
The object of Trk is seen first at frame T, in a leftover tracklet before Trk starts
(seen_at_end(L,Trk,start), L the earliest such).
*%
%*! seen_last(Trk,T)
The object of Trk is seen last at frame T, in a leftover tracklet after Trk ends.
*%
seen_first(A,T) :- seen_at_end(_,A,start), T = #min { S : seen_at_end(L,A,start), track_start(L,S) }.
seen_last(A,T)  :- seen_at_end(_,A,end),   T = #max { E : seen_at_end(L,A,end), track_end(L,E) }.

% The object comes into view where it is seen first: enters through a border at the start of
% an end sighting (one more enters hypothesis of Trk: events/enters and events/exits give
% every candidate its explains/3, kind/2 and shown atom).
border_query(L,T) :- end_detection(A,start,L), needs(A,start), track_start(L,T).
border_query(L,T) :- end_detection(A,end,L), needs(A,end), track_end(L,T).
candidate(enters(B,A,T)) :- end_detection(A,start,L), needs(A,start), track_start(L,T),
    at_border(L,T,B).
candidate(exits(B,A,T)) :- end_detection(A,end,L), needs(A,end), track_end(L,T), at_border(L,T,B).
% ... and only where it is seen first or last (a committed decision was checked in the window
% that made it, whose tracks the later windows may not all have)
:- happens(enters(B,A,T)), not committed(enters(B,A,T)), track_start(A,S), T != S,
   not seen_first(A,T).
:- happens(exits(B,A,T)), not committed(exits(B,A,T)), track_end(A,E), T != E,
   not seen_last(A,T).
:- happens(enters(B,A,T)), not committed(enters(B,A,T)), track_start(A,T), seen_first(A,_).
:- happens(exits(B,A,T)), not committed(exits(B,A,T)), track_end(A,T), seen_last(A,_).

#defined end_detection/3.
#defined noise/1.
#defined same_object/2.
#defined committed/1.
#show seen_at_end/3.
