% Hypothesis generation: the plugin interface every event and belief module uses.
%
% A module registers, for each hypothesis term E it proposes:
%   candidate(E).               E may be abduced
%   explains(E,Side,Trk).       if E happens, it explains the start or end (Side) of Trk
%   links(E,Trk1,Trk2).         (optional) E makes Trk2 the continuation of Trk1
%   kind(E,K).                  (optional) E is of event type K, charged weight(K,W)
%   cost(E,Component,W).        (optional) E costs W (integer) when it happens
%   tie_break(E).               (optional) E's costs count below all others (priority 0)
% Side is start, end, or gap(T1) for a gap the tracker bridged inside Trk (inner_gap/3).
% The core chooses which candidates happen, such that every start and end that needs it has
% exactly one explanation and no start or end has two.

%*! candidate(E)
Hypothesis term E (e.g. enters(left,3,17)) may be part of the explanation.
*%
%*! explains(E,Side,Trk)
If E happens, it explains the start (Side=start) or the end (Side=end) of track Trk.
*%
%*! links(E,Trk1,Trk2)
If E happens, Trk2 continues Trk1 as the same object.
*%
%*! cost(E,Component,W)
If E happens it costs W; Component names the part (event, gap, velocity, size, noise...).
*%
#defined candidate/1.
#defined explains/3.
#defined links/3.
#defined cost/3.

%*! committed(E)
Windowed abduction: E was decided in an earlier window; it happens, with the explanations and
links it had there (committed_explains/3, committed_links/3).
*%
#defined committed/1.
#defined committed_explains/3.
#defined committed_links/3.
candidate(E) :- committed(E).
happens(E) :- committed(E).
explains(E,S,Trk) :- committed_explains(E,S,Trk).
links(E,A,B) :- committed_links(E,A,B).

%*! happens(E)
The abduced hypothesis E is part of the explanation.
*%
{ happens(E) } :- candidate(E).

% Object persistence: whatever needs a cause has exactly one.
:- needs(Trk,S), not 1 { happens(E) : explains(E,S,Trk) } 1, not relaxed.
%*! relaxed
Set only when vxp diagnoses an unsatisfiable program (persistence becomes a preference).
*%
#defined relaxed/0.
% No start or end is explained twice (so a track has at most one predecessor and successor).
:- explains(_,S,Trk), 2 { happens(E) : explains(E,S,Trk) }.

%*! tie_break(E)
(optional) E's costs only rank it against the other explanations of the same observation,
which is explained whatever the rest of the explanation is (e.g. the cause of a gap the
tracker bridged): they count at priority 0, below all other costs (priority 1), so that they
never tip decisions such as noise or links.
*%
#defined tie_break/1.

% Preference: the explanation with the least total cost.
:~ happens(E), cost(E,C,W), not tie_break(E). [W@1,E,C]
:~ happens(E), cost(E,C,W), tie_break(E). [W@0,E,C]
