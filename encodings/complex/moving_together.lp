% Complex event: two objects move together (close, with similar velocity) over an interval.
% Needs co-visibility facts (co_visible/2, sample/2), beliefs/objects, space/orientation.

#const together_min_seconds = 1.  % an interval lasts at least this long
#const together_speed = 35.       % velocities differ by at most this % of box height per second
#const together_min_speed = 15.   % and both move at least this % of box height per second
#const together_bridge = 3.       % sampled frames in a row that may fail inside an interval
#const together_depth = 25.       % side by side: foot rows apart by at most this % of box height
#const together_near = 100.       % and centres apart by at most this % of box height (L1)

orient_query(at(A,T),at(B,T)) :- co_visible(A,B), sample(A,T), sample(B,T).

%*! step_velocity(Trk,T,VX,VY,H)
Velocity of Trk at sampled frame T (sample_velocity/4, px per second) and its box height at T.
*%
step_velocity(Trk,T,VX,VY,Y2-Y1) :- sample_velocity(Trk,T,VX,VY), box(Trk,T,_,Y1,_,Y2).
#defined sample_velocity/4.

%*! together_close(A,B,T)
At sampled frame T tracks A and B stand side by side, however they move: at one depth (their
foot rows within together_depth per cent of their height) and near (their centres within
together_near per cent of it). A pair that stops, or turns, together stays close.
*%
together_close(A,B,T) :- co_visible(A,B), near(at(A,T),at(B,T)),
    box(A,T,XA1,YA1,XA2,YA), box(B,T,XB1,YB1,XB2,YB),
    HA = YA-YA1, HB = YB-YB1, 200*|YA-YB| <= together_depth*(HA+HB),
    100*(|XA1+XA2-XB1-XB2| + |2*YA-HA-2*YB+HB|) <= together_near*(HA+HB).

%*! together_seen(A,B,T)
At sampled frame T (and near at the one before) tracks A and B are close (together_close),
at least half a box width apart (two boxes on one person are no pair), and move alike.
Strangers at the same speed a box height apart, or at different depths, are not together.
*%
together_seen(A,B,T) :- together_close(A,B,T), sample_step(K), near(at(A,T-K),at(B,T-K)),
    step_velocity(A,T,VAX,VAY,HA), step_velocity(B,T,VBX,VBY,HB),
    box(A,T,XA1,_,XA2,_), box(B,T,XB1,_,XB2,_), 2*|XA1+XA2-XB1-XB2| >= XA2-XA1+XB2-XB1,
    100*(|VAX-VBX|+|VAY-VBY|) <= together_speed*(HA+HB)/2,
    100*(|VAX|+|VAY|) >= together_min_speed*HA, 100*(|VBX|+|VBY|) >= together_min_speed*HB.

%*! together_at(A,B,T)
A and B move together at sampled frame T: seen so, or inside a break between two such frames
of at most together_bridge sampled frames (box jitter spoils single samples), or of any
length if they stay close at every sampled frame of it (together_close).
*%
together_at(A,B,T) :- together_seen(A,B,T).
together_at(A,B,T) :- together_seen(A,B,T1), together_seen(A,B,T2), sample_step(K),
    T1 < T2, T2 - T1 <= (together_bridge+1)*K, sample(A,T), sample(B,T), T1 < T, T < T2.
together_at(A,B,T) :- close_after_seen(A,B,T), close_before_seen(A,B,T).

%*! close_after_seen(A,B,T)
A and B are close at sampled frame T and at every one back to a frame they are seen together.
*%
%*! close_before_seen(A,B,T)
Likewise on to a later frame they are seen together.
*%
close_after_seen(A,B,T) :- together_close(A,B,T), sample_step(K), together_seen(A,B,T-K).
close_after_seen(A,B,T) :- together_close(A,B,T), sample_step(K), close_after_seen(A,B,T-K).
close_before_seen(A,B,T) :- together_close(A,B,T), sample_step(K), together_seen(A,B,T+K).
close_before_seen(A,B,T) :- together_close(A,B,T), sample_step(K), close_before_seen(A,B,T+K).

%*! together_start(A,B,T)
T is the first sampled frame of a run in which A and B move together.
*%
%*! together_end(A,B,T)
T is the last sampled frame of such a run.
*%
together_start(A,B,T) :- together_at(A,B,T), sample_step(K), not together_at(A,B,T-K).
together_end(A,B,T)   :- together_at(A,B,T), sample_step(K), not together_at(A,B,T+K).
%*! together_interval(A,B,T1,T2)
A maximal interval of sampled frames in which tracks A and B move together, at least
together_min_seconds long (two strangers who pass at one speed are together only briefly).
*%
together_interval(A,B,T1-K,T2) :- together_start(A,B,T1), sample_step(K), frame_rate(R),
    T2 = #min{ E : together_end(A,B,E), E >= T1 }, T2-T1+K >= together_min_seconds*R.
#defined frame_rate/1.

%*! moving_together(O1,O2,T1,T2)
Objects O1 and O2 (O1 < O2) move together between frames T1 and T2.
@kind event
@say {obj:O1} and {obj:O2} move together from frame {T1} to {T2}
@label with {O2}
*%
moving_together(OA,OB,T1,T2) :- together_interval(A,B,T1,T2), object_of(A,OA), object_of(B,OB),
    OA < OB.
moving_together(OB,OA,T1,T2) :- together_interval(A,B,T1,T2), object_of(A,OA), object_of(B,OB),
    OB < OA.
#show moving_together/4.
