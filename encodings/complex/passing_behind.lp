% Complex event: one object passes behind another (the paper's "The Bad Sleep Well" example).
% Needs events/occludes, beliefs/objects and space/orientation.

%*! passing_behind(O1,O2,T1,T2)
Object O1 passes behind object O2 between frames T1 and T2: O1 is occluded by O2 from T1 to T2
(occludes(Trk1,Trk2,Trk3,T1,T2) with Trk1, Trk2 of O1 and Trk3 of O2) and the two change
sides: O1 disappears on one side of O2 and reappears on the other.
@kind event
@say {obj:O1} passes behind {obj:O2} from frame {T1} to {T2}
@label passes behind {O2}
*%
% the occluder at T2 is where the tracker follows it then (occluder_at/3: C or a later piece)
orient_query(at(A,T1),at(C,T1)) :- candidate(occludes(A,B,C,T1,T2)).
orient_query(at(B,T2),at(D,T2)) :- candidate(occludes(A,B,C,T1,T2)), occluder_at(C,T2,D).

%*! side_query(X,Y)
The sides of tracks X and Y are asked where their boxes are apart: the occluded track and its
occluder before a gap, and after it.
*%
side_query(A,C) :- candidate(occludes(A,B,C,T1,T2)).
side_query(B,D) :- candidate(occludes(A,B,C,T1,T2)), occluder_at(C,T2,D).

%*! apart(X,Y,T)
At sampled frame T the boxes of X and Y do not overlap horizontally: one is beside the other.
*%
apart(X,Y,T) :- side_query(X,Y), sample(X,T), sample(Y,T),
    box(X,T,_,_,X2,_), box(Y,T,Y1,_,_,_), X2 < Y1.
apart(X,Y,T) :- side_query(X,Y), sample(X,T), sample(Y,T),
    box(X,T,X1,_,_,_), box(Y,T,_,_,Y2,_), Y2 < X1.
#defined sample/2.

%*! side_before(A,C,T1,S)
S is the last sampled frame up to T1, at most a second before it, at which A and C are apart.
*%
side_before(A,C,T1,S) :- candidate(occludes(A,_,C,T1,_)), frame_rate(R),
    S = #max{ T : apart(A,C,T), T1-R <= T, T <= T1 }, S >= T1-R.
%*! side_after(B,D,T2,S)
S is the first sampled frame from T2, at most a second after it, at which B and the occluder's
piece D are apart.
*%
side_after(B,D,T2,S) :- candidate(occludes(_,B,C,_,T2)), occluder_at(C,T2,D), frame_rate(R),
    S = #min{ T : apart(B,D,T), T2 <= T, T <= T2+R }, S <= T2+R.
orient_query(at(A,S),at(C,S)) :- side_before(A,C,_,S).
orient_query(at(B,S),at(D,S)) :- side_after(B,D,_,S).

%*! sides_apart(A,B,C,T1,T2,S1,S2)
The sides of the occlusion candidate(occludes(A,B,C,T1,T2)) are judged where the two are apart,
at S1 before the gap and S2 after it: a person seen again while still half behind the other
has not changed sides yet, but a second later has.
*%
sides_apart(A,B,C,T1,T2,S1,S2) :- candidate(occludes(A,B,C,T1,T2)), occluder_at(C,T2,D),
    side_before(A,C,T1,S1), side_after(B,D,T2,S2).

%*! changes_sides(A,B,C,T1,T2)
The occluded tracks A (ending at T1) and B (starting at T2) lie on opposite sides of the
occluder C (at T2: the piece of C's track seen then, occluder_at/3): where the boxes are apart
within a second of the gap (sides_apart), else at the gap's ends.
*%
changes_sides(A,B,C,T1,T2) :- sides_apart(A,B,C,T1,T2,S1,S2), occluder_at(C,T2,D),
    left_of(at(A,S1),at(C,S1)), right_of(at(B,S2),at(D,S2)).
changes_sides(A,B,C,T1,T2) :- sides_apart(A,B,C,T1,T2,S1,S2), occluder_at(C,T2,D),
    right_of(at(A,S1),at(C,S1)), left_of(at(B,S2),at(D,S2)).
changes_sides(A,B,C,T1,T2) :- candidate(occludes(A,B,C,T1,T2)), occluder_at(C,T2,D),
    not sides_apart(A,B,C,T1,T2,_,_),
    left_of(at(A,T1),at(C,T1)), right_of(at(B,T2),at(D,T2)).
changes_sides(A,B,C,T1,T2) :- candidate(occludes(A,B,C,T1,T2)), occluder_at(C,T2,D),
    not sides_apart(A,B,C,T1,T2,_,_),
    right_of(at(A,T1),at(C,T1)), left_of(at(B,T2),at(D,T2)).
#defined occluder_at/3.

passing_behind(O1,O2,T1,T2) :- occludes(A,B,C,T1,T2), changes_sides(A,B,C,T1,T2),
    object_of(A,O1), object_of(C,O2).
#show passing_behind/4.
