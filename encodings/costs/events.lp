% A cost per event type, for a domain's own events: an event module tags its hypotheses with
% kind(E,K) and the domain (or the module) gives weight(K,W), in 1/10 nat. The built-in
% events' costs are their estimated priors (costs/priors) and need no weight.

%*! kind(E,K)
Hypothesis E is an event (or belief) of type K, e.g. kind(enters(left,3,17),enters).
*%
%*! weight(K,W)
Every hypothesis of type K costs W when it happens (1/10 nat).
*%
#defined kind/2.
#defined weight/2.

cost(E,event,W) :- kind(E,K), weight(K,W), W != 0.
