% Part-whole belief: faces belong to persons (the paper's "Linkage" phenomenon).
% Needs co-visibility facts (co_visible/2, sample/2), beliefs/objects and space/rcc8.

#const upper_part = 50.           % a face lies in the upper upper_part % of its person's box
#const upper_margin = 10.         % or up to this % of its height above it (boxes cut heads)
#const cost_missing_person = 40.  % a face whose person is not detected at all
#const cost_face_unlinked = 15.   % a person track the face fits but is not assigned to

%*! upper(P,T)
Region term: the upper part of the box of person track P at sampled frame T, reaching
upper_margin per cent of the box height above its top.
*%
region(upper(P,T),X1,Y1-(Y2-Y1)*upper_margin/100,X2,Y1+(Y2-Y1)*upper_part/100) :-
    sample(P,T), track_class(P,person), box(P,T,X1,Y1,X2,Y2).

%*! face_person_sample(F,P,T)
Face track F and person track P are both visible at sampled frame T.
*%
face_person_sample(F,P,T) :- co_visible(F,P), track_class(F,face), track_class(P,person),
    sample(F,T), sample(P,T).
face_person_sample(F,P,T) :- co_visible(P,F), track_class(F,face), track_class(P,person),
    sample(F,T), sample(P,T).
rcc_query(at(F,T),upper(P,T)) :- face_person_sample(F,P,T).
%*! inside_at(F,P,T)
At sampled frame T the box of face track F is part of the upper region of person track P.
*%
inside_at(F,P,T) :- face_person_sample(F,P,T), part_of(at(F,T),upper(P,T)).

#const fit_share = 80.  % per cent of the shared sampled frames (box jitter spoils a few)

%*! fits(F,P)
While both are visible (at sampled frames, in at least fit_share per cent of them), face box F
is a tangential or non-tangential proper part of the upper part of person box P.
*%
fits(F,P) :- face_person_sample(F,P,_), N = #count{ T : face_person_sample(F,P,T) },
    K = #count{ T : inside_at(F,P,T) }, 100*K >= fit_share*N.

%*! belongs_to(Face,Person)
Belief: face track Face belongs to person track Person. Each face belongs to exactly one
person object: the person tracks it belongs to are fragments of one object (face evidence
links fragmented person tracks).
@kind belief
@say face track {Face} belongs to {who:Person}
*%
{ belongs_to(F,P) } :- fits(F,P).
%*! has_person(F)
Face track F belongs to some person track.
*%
has_person(F) :- belongs_to(F,_).

%*! missing_person(Face)
Abduced: the person of Face was never detected (dear where a kept person track fits Face).
@kind belief
@say face track {Face} belongs to a person the detector never saw
*%
{ missing_person(F) } :- track_class(F,face), not noise(F).
:- missing_person(F), has_person(F).
:- track_class(F,face), not noise(F), not has_person(F), not missing_person(F).
:- belongs_to(F,_), noise(F).
:- belongs_to(_,P), noise(P).
% one person object per face
:- belongs_to(F,P1), belongs_to(F,P2), P1 < P2, object_of(P1,O1), object_of(P2,O2), O1 != O2.
% a person shows one face at a time
:- belongs_to(F1,P), belongs_to(F2,P), F1 < F2, track_start(F1,S1), track_end(F1,E1),
   track_start(F2,S2), track_end(F2,E2), S1 <= E2, S2 <= E1.
% fragments of one face's person (and one person's face) are preferably linked; a fitting
% person track the face is not given costs each sampled frame it holds the face, so that of
% two that fit, the face goes to the one it is seen in for longer
:~ fits(F,P), inside_at(F,P,T), not belongs_to(F,P), has_person(F).
   [cost_face_unlinked@1,F,P,T,unlinked]
:~ belongs_to(F1,P), belongs_to(F2,P), F1 < F2, object_of(F1,O1), object_of(F2,O2), O1 != O2.
   [cost_face_unlinked@1,F1,F2,P,split]
:~ missing_person(F). [cost_missing_person@1,F,missing_person]
% a face said to have an unseen person while a kept person track it fits holds it: every
% sampled frame of that fit costs, so that of two faces fitting one person at once the one
% seen in its head region longer is its face (a hard rule could leave a window that
% inherits a kept face no explanation)
:~ missing_person(F), fits(F,P), inside_at(F,P,T), not noise(P).
   [cost_face_unlinked@1,F,P,T,missing_fitted]

#show belongs_to/2.
#show missing_person/1.
