% Σ_space: RCC8 on closed axis-aligned integer rectangles, decided at grounding time.
% Only pairs that some module asks for with rcc_query/2 are related (pairwise relations are
% quadratic; events ask only for what their preconditions need).

%*! region(R,X1,Y1,X2,Y2)
Region term R is the closed rectangle [X1,X2]x[Y1,Y2] (X1<X2, Y1<Y2).
*%
%*! rcc_query(A,B)
Some module needs the RCC8 relation between regions A and B.
*%
#defined rcc_query/2.
#defined region/5.

region(at(Trk,T),X1,Y1,X2,Y2) :- box(Trk,T,X1,Y1,X2,Y2).

%*! rcc8(A,B,R)
R in {dc,ec,po,eq,tpp,ntpp,tppi,ntppi} is the RCC8 relation of region A to region B.
Exactly one holds for every queried pair (jointly exhaustive, pairwise disjoint).
*%
% closures disjoint
rcc8(A,B,dc) :- rcc_query(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
                1 { AX2 < BX1; BX2 < AX1; AY2 < BY1; BY2 < AY1 }.
% closures meet, interiors do not
rcc8(A,B,ec) :- rcc_query(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
                AX2 >= BX1, BX2 >= AX1, AY2 >= BY1, BY2 >= AY1,
                1 { AX2 = BX1; BX2 = AX1; AY2 = BY1; BY2 = AY1 }.
%*! interior_meet(A,B)
Helper: the interiors of the queried regions A and B share a point.
*%
interior_meet(A,B) :- rcc_query(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
                      AX1 < BX2, BX1 < AX2, AY1 < BY2, BY1 < AY2.
rcc8(A,B,eq) :- rcc_query(A,B), region(A,X1,Y1,X2,Y2), region(B,X1,Y1,X2,Y2).
%*! inside(A,B)
Helper: region A lies in region B and differs from it (tpp or ntpp).
*%
inside(A,B) :- interior_meet(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
               BX1 <= AX1, AX2 <= BX2, BY1 <= AY1, AY2 <= BY2, not rcc8(A,B,eq).
rcc8(A,B,ntpp) :- inside(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
                  BX1 < AX1, AX2 < BX2, BY1 < AY1, AY2 < BY2.
rcc8(A,B,tpp) :- inside(A,B), not rcc8(A,B,ntpp).
%*! contains(A,B)
Helper: region A contains region B and differs from it (tppi or ntppi).
*%
contains(A,B) :- interior_meet(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
                 AX1 <= BX1, BX2 <= AX2, AY1 <= BY1, BY2 <= AY2, not rcc8(A,B,eq).
rcc8(A,B,ntppi) :- contains(A,B), region(A,AX1,AY1,AX2,AY2), region(B,BX1,BY1,BX2,BY2),
                   AX1 < BX1, BX2 < AX2, AY1 < BY1, BY2 < AY2.
rcc8(A,B,tppi) :- contains(A,B), not rcc8(A,B,ntppi).
rcc8(A,B,po) :- interior_meet(A,B), not rcc8(A,B,eq), not inside(A,B), not contains(A,B).

%*! overlaps(A,B)
The interiors of regions A and B share a point: RCC8 po, eq, tpp, ntpp, tppi or ntppi.
*%
overlaps(A,B) :- interior_meet(A,B).

%*! part_of(A,B)
Region A is a (tangential or non-tangential) proper part of region B.
*%
part_of(A,B) :- rcc8(A,B,tpp).
part_of(A,B) :- rcc8(A,B,ntpp).
