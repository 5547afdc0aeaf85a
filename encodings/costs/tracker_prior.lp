% The tracker's association as a prior: a link the tracker did not make itself costs extra.
% (Links cannot be rewarded with negative weights without making "link everything" cheap, so
% the prior charges the others.)

#const cost_untracked = 0.

cost(E,untracked,cost_untracked) :- links(E,A,B), not tracker_link(A,B), cost_untracked > 0.
