% The scene's ground plane as evidence about noise: a person's box height follows from where
% its feet stand in the image (scale_error/2, fitted per window in vxp.facts). A track whose
% boxes stray from that model is likely a false detection (a window, a bag, half a person);
% one that fits is likely real. Uses noise_len/2 of costs/noise.lp.

#const scale_tolerance = 200.   % scale_error (hundredths of sigma) a real track may show
#const cost_scale_keep = 0.     % per observed frame (capped) and sigma beyond the tolerance
#const cost_scale_noise = 0.    % per observed frame (capped), for dropping a track that fits

:~ track(Trk), not noise(Trk), scale_error(Trk,Z), Z > scale_tolerance, noise_len(Trk,L),
   W = cost_scale_keep*L*(Z - scale_tolerance)/100, W > 0. [W@1,Trk,scale]
cost(noise(Trk),scale_fit,W) :- candidate(noise(Trk)), scale_error(Trk,Z), Z <= scale_tolerance,
    noise_len(Trk,L), W = cost_scale_noise*L, W > 0.
#defined scale_error/2.
#defined noise/1.
