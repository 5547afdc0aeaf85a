%*! continues(Trk1,Trk2)
Belief: Trk2 continues Trk1 in the very next frame, no frame unseen: the object goes on where
vxp cut the tracker's tracks (where two tracks met, facts.split_encounters). Whether Trk2 is
the tracker's own continuation of Trk1 or the other track's is for the motion costs to say.
@kind belief
*%
candidate(continues(A,B)) :- link_candidate(A,B), track_end(A,T1), track_start(B,T1+1).
explains(continues(A,B),end,A)   :- candidate(continues(A,B)).
explains(continues(A,B),start,B) :- candidate(continues(A,B)).
links(continues(A,B),A,B)        :- candidate(continues(A,B)).
continues(A,B) :- happens(continues(A,B)).

%*! identity_switch(Trk1,Trk2,Trk3)
The tracker continued Trk1 by Trk2 (tracker_link), the explanation by Trk3: the tracker
switched identities there (or linked a fragment it should not have).
@kind belief
@say the tracker continued track {Trk1} by track {Trk2}, but {who:Trk1} continues as track {Trk3}: an identity switch undone
*%
identity_switch(A,B,C) :- tracker_link(A,B), same_object(A,C), B != C.
#defined tracker_link/2.

#show continues/2.
#show identity_switch/3.
