% The tracker's association as a prior: a link the tracker did not make itself costs extra.
% (Links cannot be rewarded with negative weights without making "link everything" cheap, so
% the prior charges the others.)

#const cost_untracked = 0.

cost(E,untracked,cost_untracked) :- links(E,A,B), not tracker_link(A,B), cost_untracked > 0.

% Where nothing else decides (costs tie), the tracker's own continuation stands: deviating
% from it costs 1 at priority 0, the tie-break level.
:~ happens(E), links(E,A,B), tracker_link(A,C), B != C. [1@0,E,untracked]
#defined tracker_link/2.
