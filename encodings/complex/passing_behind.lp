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

%*! changes_sides(A,B,C,T1,T2)
The occluded tracks A (ending at T1) and B (starting at T2) lie on opposite sides of the
occluder C (at T2: the piece of C's track seen then, occluder_at/3).
*%
changes_sides(A,B,C,T1,T2) :- candidate(occludes(A,B,C,T1,T2)), occluder_at(C,T2,D),
    left_of(at(A,T1),at(C,T1)), right_of(at(B,T2),at(D,T2)).
changes_sides(A,B,C,T1,T2) :- candidate(occludes(A,B,C,T1,T2)), occluder_at(C,T2,D),
    right_of(at(A,T1),at(C,T1)), left_of(at(B,T2),at(D,T2)).
#defined occluder_at/3.

passing_behind(O1,O2,T1,T2) :- occludes(A,B,C,T1,T2), changes_sides(A,B,C,T1,T2),
    object_of(A,O1), object_of(C,O2).
#show passing_behind/4.
