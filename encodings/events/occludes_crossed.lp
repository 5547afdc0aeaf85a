% Occlusion by an occluder the tracker swapped with the hidden object. Where one person passes
% behind another, the tracker often carries each track on with the other person: it continues
% the hidden one's track A by the occluder's piece X and the occluder's piece P by the hidden
% one's later track B. events/occludes follows the tracker's chains, so the occluder of the
% link A -> B would be a chain that runs into B itself, and none is proposed. The facts
% (occluder_crossed/7, computed since this module reads it) give the occluder as the explanation must then
% see it: P's chain up to the swap, X's after. Such an occlusion holds only if the explanation
% also makes P and X one object. Needs events/occludes (occlusion_cover, occludes/5,
% occluder_ends/7) and beliefs/same_object.

%*! occluded_crossed(Trk1,Trk2,Trk3,Trk4,T1,T2)
The object of Trk1 (ending at T1) and Trk2 (starting at T2) is occluded by the object the
tracker followed as Trk3 at T1 and Trk4 at T2 across a swap of the two (occluder_crossed/7);
occludes(Trk1,Trk2,Trk3,T1,T2) holds too (the hypothesis occludes_crossed/6, of the same
arguments, derives both).
@kind event
@say {who:Trk2} comes out from behind {who:Trk3} (seen as track {Trk4}) at frame {T2}, where the tracker had swapped the two
*%
rcc_query(at(A,T1),at(C,T1)) :- occluder_crossed(A,B,C,D,_,_,_), track_end(A,T1).
rcc_query(at(B,T2),at(D,T2)) :- occluder_crossed(A,B,C,D,_,_,_), track_start(B,T2).
candidate(occludes_crossed(A,B,C,D,T1,T2)) :- occluder_crossed(A,B,C,D,_,_,P),
    P >= occlusion_cover, link_candidate(A,B), track_end(A,T1), track_start(B,T2), T1 < T2,
    overlaps(at(A,T1),at(C,T1)), overlaps(at(B,T2),at(D,T2)).
explains(occludes_crossed(A,B,C,D,T1,T2),end,A)   :- candidate(occludes_crossed(A,B,C,D,T1,T2)).
explains(occludes_crossed(A,B,C,D,T1,T2),start,B) :- candidate(occludes_crossed(A,B,C,D,T1,T2)).
links(occludes_crossed(A,B,C,D,T1,T2),A,B)        :- candidate(occludes_crossed(A,B,C,D,T1,T2)).
% An occlusion as any other: its event cost, its frames at the occlusion rate, its ends
% checked as any occlusion's (events/occludes_ground reads occluder_ends/7).
kind(occludes_crossed(A,B,C,D,T1,T2),occludes)  :- candidate(occludes_crossed(A,B,C,D,T1,T2)).
gap(occludes_crossed(A,B,C,D,T1,T2),occlusion,T1,T2) :- candidate(occludes_crossed(A,B,C,D,T1,T2)).
occluder_ends(occludes_crossed(A,B,C,D,T1,T2),A,T1,C,B,T2,D) :-
    candidate(occludes_crossed(A,B,C,D,T1,T2)).
occluded_crossed(A,B,C,D,T1,T2) :- happens(occludes_crossed(A,B,C,D,T1,T2)).
occludes(A,B,C,T1,T2) :- occluded_crossed(A,B,C,D,T1,T2).
% The occluder is one object across the swap, and a real one at both ends.
:- happens(occludes_crossed(A,B,C,D,T1,T2)), occluder_crossed(A,B,C,D,P,X,_),
   not same_object(P,X).
:- happens(occludes_crossed(A,B,C,D,T1,T2)), noise(C).
:- happens(occludes_crossed(A,B,C,D,T1,T2)), noise(D).
#defined occluder_crossed/7.
#defined same_object/2.
#defined noise/1.
#show occluded_crossed/6.
