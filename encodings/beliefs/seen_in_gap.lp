% Leftover detections inside a gap: the hidden object, seen weakly. With the tracker's
% leftovers (track_unsure/1), detections the confident tracking did not use become tracklets
% of their own; one that lies in a gap of an object and on its path (gap_detection/3, from
% vxp.facts) is that object, half occluded or poorly detected, rather than a false detection.
% Needs beliefs/same_object.

%*! seen_in_gap(L,Trk1,Trk2)
Belief: leftover tracklet L shows the object hidden in the gap from Trk1 to Trk2 (a link that
happens), or in the gap the tracker bridged inside Trk1 = Trk2. L is then neither noise nor
an object of its own; the corrected track passes through its boxes (or keeps Trk1's own).
@kind belief
@say track {L} (weak detections) shows {who:Trk1} while it is hidden
*%
candidate(seen_in_gap(L,A,B)) :- gap_detection(A,B,L).
explains(seen_in_gap(L,A,B),start,L) :- candidate(seen_in_gap(L,A,B)).
explains(seen_in_gap(L,A,B),end,L)   :- candidate(seen_in_gap(L,A,B)).
explains(seen_in_gap(L,A,B),gap(T),L) :- candidate(seen_in_gap(L,A,B)), inner_gap(L,T,_).
:- happens(seen_in_gap(L,A,B)), A != B, not same_object(A,B).
:- happens(seen_in_gap(L,A,A)), noise(A).
seen_in_gap(L,A,B) :- happens(seen_in_gap(L,A,B)).
%*! sighting_fit(Trk1,Trk2,L,W)
Leftover L lying on the path of the object hidden between Trk1 and Trk2 speaks W (1/10 nat)
for its showing that object rather than a false detection (vxp.evidence.sighting_fit: at
most the evidence against L's own detections, so a sighting is never rewarded).
*%
#defined sighting_fit/4.
cost(seen_in_gap(L,A,B),fit,-W) :- candidate(seen_in_gap(L,A,B)), sighting_fit(A,B,L,W), W > 0.
% Where a sighting and noise cost the same, the leftover on the path is the sighting (a
% tie-break below every cost, priority -1).
:~ noise(L), candidate(seen_in_gap(L,A,B)), same_object(A,B). [1@-1,L,unseen]
:~ noise(L), candidate(seen_in_gap(L,A,A)). [1@-1,L,unseen]
%*! sighting(L)
Track L shows another track's object (a sighting module's belief, e.g. seen_in_gap):
it is part of that object, not a track kept on its own nor an object of its own.
*%
sighting(L) :- seen_in_gap(L,_,_).

#defined track_unsure/1.
#defined same_object/2.
#defined gap_detection/3.
#defined noise/1.
#show seen_in_gap/3.
