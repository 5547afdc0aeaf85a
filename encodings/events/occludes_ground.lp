% Occlusion on a ground plane: the occluder stands nearer the camera, so its box reaches lower
% in the image than the box it hides (a camera above head height looking at people on a
% floor: street scenes, film sets). A gap where the nearer of two crossing people is lost is a
% detector miss, not an occlusion by the one behind. Needs events/occludes.

#const ground_margin = 5.  % per cent of the hidden box's height the occluder's foot may lie above

%*! occluder_behind(E)
Occlusion hypothesis E (hiding the object of Trk1/Trk2 behind Trk3 at T1 and Trk4 at T2:
occluder_ends/7) has the occluders' boxes end higher in the image than the hidden box, by more
than ground_margin per cent of the hidden box's height, on the mean of the gap's two ends (the
mean evens out some of the boxes' jitter): the occluder stands behind. Forbidden.
*%
occluder_behind(E) :- occluder_ends(E,A,T1,C,B,T2,D),
    region(at(A,T1),_,AY1,_,AY2), region(at(C,T1),_,_,_,CY2),
    region(at(B,T2),_,BY1,_,BY2), region(at(D,T2),_,_,_,DY2),
    100*((AY2 - CY2) + (BY2 - DY2)) > ground_margin*((AY2 - AY1) + (BY2 - BY1)).
:- happens(E), occluder_behind(E).
#defined happens/1.
#defined occluder_ends/7.
