% An object comes into view moving into the image and leaves moving out of it. Entering through
% a border while the track's velocity points out through it, or leaving while it points in,
% costs cost_heading: a person who walks along the border, or turns there, and is lost for a
% while is more likely hidden or missed than gone and back (simulated scenes: entries and
% exits at the border in the middle of a walk; README).

#const cost_heading = 0.

%*! wrong_heading(E)
Hypothesis E has its object enter through border B while its start velocity points out
through B, or exit through B while its end velocity points in (space/borders heading/4).
*%
heading_query(Trk,start) :- candidate(enters(_,Trk,_)).
heading_query(Trk,end)   :- candidate(exits(_,Trk,_)).
wrong_heading(enters(B,Trk,T)) :- candidate(enters(B,Trk,T)), heading(Trk,start,B,out).
wrong_heading(exits(B,Trk,T))   :- candidate(exits(B,Trk,T)), heading(Trk,end,B,in).
cost(E,heading,cost_heading) :- wrong_heading(E), cost_heading > 0.
#defined heading/4.
