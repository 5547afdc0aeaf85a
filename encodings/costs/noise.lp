% Cost of believing a track is a false detection: it grows with the track's observed length
% (up to a cap) and its confidence, so short, unsure tracks are cheap to call noise.

#const noise_base = 0.
#const noise_per_frame = 6.      % per observed frame at the top confidence rank
#const noise_len_cap = 40.       % frames beyond this add nothing
#const noise_conf_floor = 200.   % a track of rank 0 still costs floor/(floor+1000) per frame
#const noise_confirmed = 0.      % extra, for a track the tracker confirmed

%*! noise_len(Trk,L)
The observed length of Trk, capped at noise_len_cap frames (min written with |.|).
*%
noise_len(Trk,(N + noise_len_cap - |N - noise_len_cap|)/2) :- track_len(Trk,N).

cost(noise(Trk),noise,W) :- candidate(noise(Trk)), noise_len(Trk,L), track_conf(Trk,C),
    W = noise_base + noise_per_frame*L*(noise_conf_floor + C)/(noise_conf_floor + 1000), W > 0.
cost(noise(Trk),confirmed,noise_confirmed) :- candidate(noise(Trk)), track_confirmed(Trk),
    noise_confirmed > 0.
#defined track_confirmed/1.

% The other side of the trade-off: keeping an unsure track costs too. Below keep_conf (a
% confidence rank per mille) each kept frame costs in proportion to how far below it is, so
% that a long track of unsure detections (a false detector response that persists) can be
% noise although calling it so is not cheap.
#const keep_conf = 0.
#const keep_per_frame = 0.

% A sighting (sighting/1: a leftover tracklet seen in a gap or at an end of an object) is not
% kept as a track of its own: the object's track vouches for it, and it only gives its boxes.
:~ track(Trk), not noise(Trk), not sighting(Trk), noise_len(Trk,L), track_conf(Trk,C),
   C < keep_conf, keep_forgiven(Trk,F), W = keep_per_frame*L*(keep_conf - C)*(100 - F)/100000,
   W > 0. [W@1,Trk,keep]
#defined sighting/1.

% A detector sees less of a person behind others and is less sure of it: with keep_cover, the
% keep cost shrinks with the track's mean cover by others (track_cover/2, facts.track_cover),
% by keep_cover per cent of it per per cent covered, to nothing at 100/keep_cover per cent.
#const keep_cover = 0.
%*! keep_forgiven(Trk,F)
The per cent of Trk's keep cost forgiven since others cover it (0 without track_cover/2 or
with keep_cover 0; at most 100, min written with |.|).
*%
keep_forgiven(Trk,0) :- track(Trk), not track_cover(Trk,_).
keep_forgiven(Trk,(F + 100 - |F - 100|)/2) :- track_cover(Trk,P), F = P*keep_cover/100.
#defined track_cover/2.
