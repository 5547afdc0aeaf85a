% Cost of believing a track is a false detection: it grows with the track's observed length
% (up to a cap) and its confidence, so short, unsure tracks are cheap to call noise.

#const noise_base = 0.
#const noise_per_frame = 6.      % per observed frame at the top confidence rank
#const noise_len_cap = 40.       % frames beyond this add nothing
#const noise_conf_floor = 200.   % a track of rank 0 still costs floor/(floor+1000) per frame

cost(noise(Trk),noise,W) :- candidate(noise(Trk)), track_len(Trk,N), track_conf(Trk,C),
    L = (N + noise_len_cap - |N - noise_len_cap|)/2,
    W = noise_base + noise_per_frame*L*(noise_conf_floor + C)/(noise_conf_floor + 1000), W > 0.
