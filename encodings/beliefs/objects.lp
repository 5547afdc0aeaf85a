% Objects: maximal same_object chains of tracks. Complex events speak of objects.

%*! object_of(Trk,O)
Track Trk belongs to object O; O is the id of the object's first track (stable, and the id
vxp gives the object in the corrected tracks). Noise tracks belong to no object.
*%
#defined noise/1.
%*! first_track(Trk)
Trk is kept (not noise) and continues no other track: its id names an object.
*%
%*! has_predecessor(Trk)
Some track is continued by Trk (same_object).
*%
first_track(Trk) :- track(Trk), not noise(Trk), not has_predecessor(Trk).
has_predecessor(Trk) :- same_object(_,Trk).
object_of(Trk,Trk) :- first_track(Trk).
object_of(Trk2,O) :- object_of(Trk1,O), same_object(Trk1,Trk2).

%*! object(O)
O is an object of the explanation.
*%
object(O) :- object_of(_,O).
