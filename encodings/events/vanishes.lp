%*! vanishes(Trk,T)
The object of Trk is last detected at frame T away from the borders with nothing occluding it:
the detector misses it from then on. The fallback counterpart of appears/2.
@kind event
@say {who:Trk} is last detected at frame {T}, away from the borders
@label vanishes
*%
candidate(vanishes(Trk,T)) :- needs(Trk,end), track_end(Trk,T).
explains(vanishes(Trk,T),end,Trk) :- candidate(vanishes(Trk,T)).
kind(vanishes(Trk,T),vanishes) :- candidate(vanishes(Trk,T)).
vanishes(Trk,T) :- happens(vanishes(Trk,T)).
#show vanishes/2.
