% Border regions of the frame: a strip of border_margin per mille of the image width (left,
% right) or height (top, bottom) along each edge, reaching far outside the image so that boxes
% cut by the edge overlap it.

#const border_margin = 20.

%*! border(B)
B in {left,right,top,bottom} is a border of the frame; border(B) is also the region term.
*%
border(left;right;top;bottom).
region(border(left),  -1000000,-1000000, MX,      1000000) :- frame_size(W,H), MX = W*border_margin/1000 + 1.
region(border(right), W-MX,    -1000000, 1000000, 1000000) :- frame_size(W,H), MX = W*border_margin/1000 + 1.
region(border(top),   -1000000,-1000000, 1000000, MY)      :- frame_size(W,H), MY = H*border_margin/1000 + 1.
region(border(bottom),-1000000, H-MY,    1000000, 1000000) :- frame_size(W,H), MY = H*border_margin/1000 + 1.

%*! at_border(Trk,T,B)
The box of Trk at frame T overlaps border B.
*%
#defined border_query/2.
%*! border_query(Trk,T)
Some module needs to know which borders the box of Trk at T overlaps.
*%
rcc_query(at(Trk,T),border(B)) :- border_query(Trk,T), border(B).
at_border(Trk,T,B) :- border_query(Trk,T), border(B), overlaps(at(Trk,T),border(B)).

% Which way a track moves at a border: heading(Trk,Side,B,out) when its velocity at its start
% or end (Side) points out of the image through border B, heading(Trk,Side,B,in) when into it.
%*! heading_query(Trk,Side)
Some module needs to know which way Trk heads at its start or end (Side).
*%
#defined heading_query/2.
%*! heading(Trk,Side,B,D)
The velocity of Trk at Side (start or end) points out of (D = out) or into (D = in) the image
through border B (velocity/4; no fact when the velocity is unknown or parallel to B).
*%
heading(Trk,S,left,out)   :- heading_query(Trk,S), velocity(Trk,S,VX,_), VX < 0.
heading(Trk,S,left,in)    :- heading_query(Trk,S), velocity(Trk,S,VX,_), VX > 0.
heading(Trk,S,right,out)  :- heading_query(Trk,S), velocity(Trk,S,VX,_), VX > 0.
heading(Trk,S,right,in)   :- heading_query(Trk,S), velocity(Trk,S,VX,_), VX < 0.
heading(Trk,S,top,out)    :- heading_query(Trk,S), velocity(Trk,S,_,VY), VY < 0.
heading(Trk,S,top,in)     :- heading_query(Trk,S), velocity(Trk,S,_,VY), VY > 0.
heading(Trk,S,bottom,out) :- heading_query(Trk,S), velocity(Trk,S,_,VY), VY > 0.
heading(Trk,S,bottom,in)  :- heading_query(Trk,S), velocity(Trk,S,_,VY), VY < 0.
#defined velocity/4.
