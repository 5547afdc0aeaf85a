%*! same_object(Trk1,Trk2)
Belief: tracks Trk1 and Trk2 belong to the same object; Trk2 directly continues Trk1, as
abduced by a linking event (occludes, missing_det, ...).
@kind belief
*%
same_object(Trk1,Trk2) :- happens(E), links(E,Trk1,Trk2).

% Tracks of one object never overlap in time.
:- same_object(Trk1,Trk2), track_end(Trk1,E), track_start(Trk2,S), S <= E.

#show same_object/2.
