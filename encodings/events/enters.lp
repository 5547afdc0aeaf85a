%*! enters(Border,Trk,T)
The object of track Trk enters the scene through Border at frame T: Trk starts at T with its
box overlapping that border region.
@kind event
@say {who:Trk} enters from the {Border} at frame {T}
@label enters {Border}
*%
border_query(Trk,T) :- needs(Trk,start), track_start(Trk,T).
candidate(enters(B,Trk,T)) :- needs(Trk,start), track_start(Trk,T), at_border(Trk,T,B).
explains(enters(B,Trk,T),start,Trk) :- candidate(enters(B,Trk,T)).
kind(enters(B,Trk,T),enters) :- candidate(enters(B,Trk,T)).
enters(B,Trk,T) :- happens(enters(B,Trk,T)).
#show enters/3.
