% A cost per event type: an event module tags its hypotheses with kind(E,K) and the domain
% gives weight(K,W); the weights below are defaults, set from the domain YAML (constants).

%*! kind(E,K)
Hypothesis E is an event (or belief) of type K, e.g. kind(enters(left,3,17),enters).
*%
%*! weight(K,W)
Every hypothesis of type K costs W when it happens.
*%
#defined kind/2.
#defined weight/2.

#const cost_enters = 10.
#const cost_exits = 10.
#const cost_missing_det = 5.
#const cost_occludes = 5.
#const cost_appears = 60.
#const cost_vanishes = 60.

weight(enters,cost_enters).
weight(exits,cost_exits).
weight(missing_det,cost_missing_det).
weight(occludes,cost_occludes).
weight(appears,cost_appears).
weight(vanishes,cost_vanishes).

cost(E,event,W) :- kind(E,K), weight(K,W), W != 0.
