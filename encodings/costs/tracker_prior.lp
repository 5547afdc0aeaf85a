% Where nothing else decides (costs tie), the tracker's own continuation stands: deviating
% from it costs 1 at priority 0, the tie-break level.
:~ happens(E), links(E,A,B), tracker_link(A,C), B != C. [1@0,E,untracked]
#defined tracker_link/2.
#defined happens/1.
