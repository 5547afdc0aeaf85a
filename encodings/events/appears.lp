%*! appears(Trk,T)
The object of Trk is first detected at frame T away from the borders with nothing occluding
it: the detector had missed it until then (e.g. too small in the distance). A fallback cause,
more expensive than the others, so that persistence does not force real tracks to be noise.
@kind event
@say {who:Trk} is first detected at frame {T}, away from the borders
@label appears
*%
candidate(appears(Trk,T)) :- needs(Trk,start), track_start(Trk,T).
explains(appears(Trk,T),start,Trk) :- candidate(appears(Trk,T)).
kind(appears(Trk,T),appears) :- candidate(appears(Trk,T)).
appears(Trk,T) :- happens(appears(Trk,T)).
#show appears/2.
