% Orientation and proximity of boxes, for complex events (passing_behind, moving_together).

%*! orient_query(A,B)
Some module needs the left/right relation or proximity of regions A and B.
*%
#defined orient_query/2.
#const near_factor = 100.

%*! left_of(A,B)
The centre of region A lies left of the centre of region B.
*%
left_of(A,B) :- orient_query(A,B), region(A,AX1,_,AX2,_), region(B,BX1,_,BX2,_), AX1+AX2 < BX1+BX2.
%*! right_of(A,B)
The centre of region A lies right of the centre of region B.
*%
right_of(A,B) :- orient_query(A,B), region(A,AX1,_,AX2,_), region(B,BX1,_,BX2,_), AX1+AX2 > BX1+BX2.

%*! near(A,B)
The centres of A and B are closer (L1 distance) than near_factor per cent of their mean height.
*%
near(A,B) :- orient_query(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
             D = |(AX1+AX2)-(BX1+BX2)| + |(AY1+AY2)-(BY1+BY2)|,
             100*D <= near_factor*((AY2-AY1)+(BY2-BY1)).
