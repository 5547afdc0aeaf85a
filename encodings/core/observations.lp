% Observations (VO): the facts vxp generates from the tracker's tracklets.
% All coordinates are integer pixels; confidences per mille; costs in 1/10 nat.

%*! track(Trk)
Trk is a tracklet of the tracker (an integer id).
*%
%*! track_class(Trk,Cls)
Trk is a track of object class Cls (a constant such as person or face).
*%
%*! track_start(Trk,T)
T is the first observed frame of Trk.
*%
%*! track_end(Trk,T)
T is the last observed frame of Trk.
*%
%*! track_len(Trk,N)
Trk holds N observed (detected) frames.
*%
%*! track_conf(Trk,C)
C is the mean P(true | score) of the detections of Trk, per mille (vxp.confidence).
*%
%*! track_confirmed(Trk)
The tracker confirmed Trk (enough confident detections in a row); the others are tentative
tracks or leftovers, which tracking alone would drop.
*%
%*! track_unsure(Trk)
Trk was tracked from the detections the confident tracks left over (tracker.leftovers).
*%
%*! gap_detection(Trk1,Trk2,L)
Leftover tracklet L (track_unsure) lies strictly inside the gap between the end of Trk1 and
the start of Trk2 (a link candidate), or inside a gap the tracker bridged in Trk1 = Trk2, and
its boxes overlap the hidden object's interpolated or predicted boxes there.
*%
%*! box(Trk,T,X1,Y1,X2,Y2)
The box of Trk at frame T, closed rectangle [X1,X2]x[Y1,Y2] in pixels. Emitted only at the
frames that events look at (track starts and ends, and candidate occluders there).
*%
%*! velocity(Trk,Side,VX,VY)
Velocity of Trk's box centre at its start or end (Side), in pixels per second, fitted over
its first or last observed frames (absent for tracklets too short for a fit).
*%
%*! height(Trk,Side,H)
Box height of Trk at its start or end (Side) in pixels.
*%
%*! link_candidate(Trk1,Trk2)
Trk2 may continue Trk1: same class, Trk1 ends before Trk2 starts, within the maximum gap and
the motion gate (pre-gated in Python, the ASP modules decide). A longer gap (up to
facts.occluded_max_gap) only where an occluder_candidate meets the hidden path at every frame.
*%
%*! tracker_link(Trk1,Trk2)
The tracker itself continued Trk1 by Trk2 (vxp cut one of its tracks at a gap so that the gap
is explained); always a link_candidate too.
*%
%*! occluder_candidate(Trk1,Trk2,Trk3)
Trk3 (of their class) spans the gap of link_candidate(Trk1,Trk2) and its box meets theirs at
the gap's ends.
*%
%*! occluder_cover(Trk1,Trk2,Trk3,P)
At some frame of the gap of link_candidate(Trk1,Trk2), the box of Trk3 covers P per cent of
the hidden object's box (interpolated between the end of Trk1 and the start of Trk2). Trk3's
boxes are its running mean over a few frames (detections jitter), without lone jumps of its
track onto another object's detection.
*%
%*! inner_gap(Trk,T1,T2)
The tracker bridged a gap of Trk: detected at T1 and T2, only predicted strictly between.
*%
%*! occluder_at(Trk3,T,Trk4)
The occluder candidate Trk3 (of a link or an inner gap ending at T) is seen at frame T in
track Trk4: Trk3 itself, or a later piece of the same tracker track that vxp cut apart
(split_tracklets), across at most facts.occluder_gaps frames the tracker only predicted
(where the earlier piece stands for it). The cut where two people meet is where one hides the
other; the occluder is the tracker's track, whoever abduction says continues its pieces.
*%
%*! gap_occluder(Trk,T1,Trk3,P)
Trk3 (of Trk's class) spans the inner gap of Trk that starts at T1, its box meets Trk's at
both ends of the gap, and at some frame of the gap it covers P per cent of Trk's predicted box
(Trk3's boxes as for occluder_cover/4).
*%
%*! occluder_pair(Trk1,Trk2,Trk3,Trk4,P)
Two occluders of the gap of link_candidate(Trk1,Trk2), another object each, both spanning it:
Trk3's box meets Trk1's at the gap's start, Trk4's meets Trk2's at its end, at every frame of
the gap the hidden object's box (interpolated) meets one of them, each hides more of it than
the other at some frame (it passes from one to the other), no track lies on its path there,
and at some frame the two cover P per cent of it together (emitted only when the domain
asks for occluder pairs, for events/occludes_in_turn).
*%
%*! gap_occluder_pair(Trk,T1,Trk3,Trk4,P)
As occluder_pair/5, for the inner gap of Trk that starts at T1 (Trk's predicted boxes).
*%
%*! occluder_crossed(Trk1,Trk2,Trk3,Trk4,P,X,Cover)
The tracker swapped the object of link_candidate(Trk1,Trk2) with its occluder in the gap: it
continued Trk1 by X and the occluder's piece P by Trk2. The occluder is then P's tracker track
up to P, and X's from X on (at most facts.occluder_gaps frames between them, both within the
gap): Trk3 is its piece at Trk1's end, Trk4 at Trk2's start, their boxes meet the hidden one's
there, at some frame of the gap it covers Cover per cent of the hidden box, and
link_candidate(P,X) holds (emitted only when the domain asks for crossed occluders, for
events/occludes_crossed).
*%
%*! co_visible(Trk1,Trk2)
Trk1 < Trk2 are visible at once and come close at some sampled frame (emitted only when the
domain asks for co-visibility, for complex events and part-whole beliefs).
*%
%*! sample(Trk,T)
Frame T is a sampled frame of Trk within a co-visible pair; box(Trk,T,...) holds its box.
*%
%*! sample_velocity(Trk,T,VX,VY)
Velocity of Trk's box centre at sampled frame T, pixels per second, fitted over its observed
frames within two sample steps either side.
*%
%*! sample_step(K)
Sampled frames are the multiples of K.
*%
%*! frame_size(W,H)
The image is W x H pixels.
*%
%*! frame_rate(F)
The video has F frames per second (rounded to an integer).
*%
%*! video(T0,T1)
The video runs from frame T0 to frame T1.
*%
#defined track/1.
#defined track_class/2.
#defined track_start/2.
#defined track_end/2.
#defined track_len/2.
#defined track_conf/2.
#defined track_unsure/1.
#defined track_confirmed/1.
#defined gap_detection/3.
#defined box/6.
#defined velocity/4.
#defined height/3.
#defined link_candidate/2.
#defined occluder_candidate/3.
#defined occluder_cover/4.
#defined inner_gap/3.
#defined gap_occluder/4.
#defined occluder_pair/5.
#defined gap_occluder_pair/5.
#defined occluder_crossed/7.
#defined occluder_at/3.
#defined tracker_link/2.
#defined co_visible/2.
#defined sample/2.
#defined sample_velocity/4.
#defined sample_step/1.
#defined frame_size/2.
#defined video/2.
#defined frame_rate/1.

%*! window(A,B)
The frames whose track starts and ends this solve decides (the whole video, or one window of
windowed abduction; earlier decisions come as committed/1 facts, see core/hypotheses.lp).
*%
#defined window/2.
%*! decided(A,B)
The frames decided now: window(A,B) if given, else the whole video.
*%
decided(A,B) :- window(A,B).
decided(A,B) :- video(A,B), not windowed.
windowed :- window(_,_).

%*! needs(Trk,Side)
The start or end (Side) of Trk must be explained: starts after the first frame and ends before
the last frame of the video (object persistence), within the window being decided. So must
each gap the tracker bridged inside Trk (Side = gap(T1), the gap's first frame T1).
*%
needs(Trk,start) :- track_start(Trk,T), video(T0,_), T > T0, decided(A,B), A <= T, T <= B.
needs(Trk,end)   :- track_end(Trk,T),   video(_,T1), T < T1, decided(A,B), A <= T, T <= B.
needs(Trk,gap(T)) :- inner_gap(Trk,T,_), decided(A,B), A <= T, T <= B.

%*! at(Trk,T)
Region term: the box of Trk at frame T (see space/).
*%
