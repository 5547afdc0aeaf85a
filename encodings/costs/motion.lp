% Motion costs of a link, under a constant-velocity model: how much the end velocity of Trk1,
% the velocity implied across the gap and the start velocity of Trk2 differ, and how much the
% box height changes. Both are relative to the box height, so they mean the same near and far.

#const cost_velocity = 10.  % per box height per second of velocity change
#const cost_size = 10.      % per 100 % change of box height

#const velocity_min_gap = 5. % frames; across shorter gaps box jitter swamps the gap velocity

%*! short_link(E)
Linking hypothesis E bridges fewer than velocity_min_gap frames: its gap velocity would
measure box jitter (a 5 px jitter across one frame reads as 125 px/s at 25 fps), so the two
tracks' own fitted velocities are compared instead.
*%
short_link(E) :- links(E,A,B), track_end(A,T1), track_start(B,T2), T2 - T1 < velocity_min_gap.

%*! gap_velocity(E,VX,VY)
The velocity (pixels per second) that linking hypothesis E implies across its gap, from the
end box of Trk1 to the start box of Trk2 (not for short links).
*%
gap_velocity(E,VX,VY) :- links(E,A,B), not short_link(E), track_end(A,T1), track_start(B,T2), frame_rate(F),
    box(A,T1,AX1,AY1,AX2,AY2), box(B,T2,BX1,BY1,BX2,BY2),
    VX = F*((BX1+BX2)-(AX1+AX2))/(2*(T2-T1)), VY = F*((BY1+BY2)-(AY1+AY2))/(2*(T2-T1)).

%*! link_height(E,H)
The mean box height of the two tracks that E links, where they meet the gap.
*%
link_height(E,(HA+HB)/2) :- links(E,A,B), height(A,end,HA), height(B,start,HB).

% velocity change on each side of the gap; a side whose tracklet is too short to have a
% velocity estimate adds nothing
%*! dv(E,Side,D)
The velocity change D (px/s, L1) between the gap's mean velocity under hypothesis E and the
linked track's own velocity at its Side next to the gap; for a short link (Side=across),
between the end velocity of Trk1 and the start velocity of Trk2, counted for both sides.
*%
dv(E,end,  |VX-GX|+|VY-GY|) :- gap_velocity(E,GX,GY), links(E,A,_), velocity(A,end,VX,VY).
dv(E,start,|VX-GX|+|VY-GY|) :- gap_velocity(E,GX,GY), links(E,_,B), velocity(B,start,VX,VY).
dv(E,across,2*(|AX-BX|+|AY-BY|)) :- short_link(E), links(E,A,B),
    velocity(A,end,AX,AY), velocity(B,start,BX,BY).
%*! velocity_slack_of(E,Side,X)
The part X (px/s) of the velocity change dv(E,Side,_) that the velocity fits' own errors
explain, which costs nothing: velocity_slack per cent of the standard error of the linked
track's fitted velocity at Side (velocity_error/3); for a short link, of both tracks' (counted
twice, as its change is). A velocity fitted to a few jittered boxes is uncertain, and a link
should not pay for that (min_velocity_frames drops such velocities altogether; this grades it).
*%
#const velocity_slack = 0.  % per cent of the fits' standard errors
velocity_slack_of(E,end,velocity_slack*X/100) :- dv(E,end,_), links(E,A,_), velocity_error(A,end,X).
velocity_slack_of(E,start,velocity_slack*X/100) :- dv(E,start,_), links(E,_,B), velocity_error(B,start,X).
velocity_slack_of(E,across,2*velocity_slack*(X+Y)/100) :- dv(E,across,_), links(E,A,B),
    velocity_error(A,end,X), velocity_error(B,start,Y).
cost(E,velocity(S),W) :- dv(E,S,D), velocity_slack_of(E,S,X), link_height(E,H), H > 0,
    W = cost_velocity*(D-X)/H, W > 0.
cost(E,velocity(S),W) :- dv(E,S,D), not velocity_slack_of(E,S,_), link_height(E,H), H > 0,
    W = cost_velocity*D/H, W > 0.

cost(E,size,W) :- links(E,A,B), height(A,end,HA), height(B,start,HB),
    W = cost_size*2*|HA-HB|/(HA+HB), W > 0.

#const cost_position = 0.   % per box height of constant-velocity prediction error

%*! predicted_error(E,D)
Twice the L1 distance (pixels) between the start box centre of Trk2 and the end box centre of
Trk1 carried forward across the gap at Trk1's end velocity (constant velocity).
*%
predicted_error(E,D) :- links(E,A,B), track_end(A,T1), track_start(B,T2), frame_rate(F),
    box(A,T1,AX1,AY1,AX2,AY2), box(B,T2,BX1,BY1,BX2,BY2), velocity(A,end,VX,VY),
    D = |(AX1+AX2) + 2*VX*(T2-T1)/F - (BX1+BX2)| + |(AY1+AY2) + 2*VY*(T2-T1)/F - (BY1+BY2)|.
cost(E,position,W) :- predicted_error(E,D), link_height(E,H), H > 0,
    W = cost_position*D/(2*H), W > 0.
