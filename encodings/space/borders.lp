% Border regions of the frame: a strip along each edge, border_band(MX,MY) pixels wide (left,
% right) and high (top, bottom), reaching far outside the image so that boxes cut by the edge
% overlap it. vxp.evidence sets the band (BORDER_PER_MILLE of the image) and reads starts and
% ends at it the same way for the priors of entering and exiting.

%*! border_band(MX,MY)
The border strips are MX pixels wide at the left and right edge and MY high at the top and
bottom edge (from vxp.evidence).
*%
#defined border_band/2.
%*! border(B)
B in {left,right,top,bottom} is a border of the frame; border(B) is also the region term.
*%
border(left;right;top;bottom).
region(border(left),  -10000000,-10000000, MX,       10000000) :- border_band(MX,_).
region(border(right), W-MX,     -10000000, 10000000, 10000000) :- frame_size(W,_), border_band(MX,_).
region(border(top),   -10000000,-10000000, 10000000, MY)       :- border_band(_,MY).
region(border(bottom),-10000000, H-MY,     10000000, 10000000) :- frame_size(_,H), border_band(_,MY).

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
