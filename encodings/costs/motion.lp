% A link's motion: how well the start of Trk2 fits where Trk1's end, moved on at its velocity
% for the frames between, predicts it (the spread of that prediction measured on the
% sequence's own tracks at each lag: vxp.evidence), and its height the one Trk1 had, against
% Trk2 being a new object (its start anywhere in the image, its height any the sequence
% shows). A link that fits well costs less than nothing.

%*! link_motion(Trk1,Trk2,W)
-log of the likelihood ratio that Trk2 continues Trk1 (its start box where Trk1's motion
puts it) against Trk2 being a new object, in 1/10 nat (negative: the link fits).
*%
#defined link_motion/3.

cost(E,motion,W) :- links(E,A,B), link_motion(A,B,W), W != 0.
