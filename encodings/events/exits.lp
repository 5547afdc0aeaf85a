%*! exits(Border,Trk,T)
The object of track Trk leaves the scene through Border at frame T: Trk ends at T with its box
overlapping that border region.
@kind event
@say {who:Trk} exits to the {Border} at frame {T}
@label exits {Border}
*%
border_query(Trk,T) :- needs(Trk,end), track_end(Trk,T).
candidate(exits(B,Trk,T)) :- needs(Trk,end), track_end(Trk,T), at_border(Trk,T,B).
explains(exits(B,Trk,T),end,Trk) :- candidate(exits(B,Trk,T)).
kind(exits(B,Trk,T),exits) :- candidate(exits(B,Trk,T)).
exits(B,Trk,T) :- happens(exits(B,Trk,T)).
#show exits/3.
