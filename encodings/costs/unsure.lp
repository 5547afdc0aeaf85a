% Tracks made of leftover detections (track_unsure/1) are kept only as parts of an object:
% kept alone, unlinked, an unsure track costs cost_unsure_alone. Confident tracks vouch for
% the objects; leftovers extend them (earlier starts, filled gaps) or are noise.

#const cost_unsure_alone = 100.

%*! chained(Trk)
Trk is linked to a confident track by a happening hypothesis (as predecessor or successor).
*%
chained(Trk) :- happens(E), links(E,Trk,U), not track_unsure(U).
chained(Trk) :- happens(E), links(E,U,Trk), not track_unsure(U).
#defined track_unsure/1.
#defined noise/1.

:~ track_unsure(Trk), not noise(Trk), not chained(Trk). [cost_unsure_alone@1,Trk,unsure]
