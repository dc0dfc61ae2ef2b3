## ridelab golden data: MATLAB's gbellmf, 1 ./ (1 + (((x - c) / a) .^ 2) .^ b), evaluated point by
## point with pow (the toolkit's own computes abs((x - c) / a) ^ (2 b)).
function y = gbellmf (x, params)
  a = params(1);
  b = params(2);
  c = params(3);
  y = arrayfun (@(v) 1 / (1 + (((v - c) / a) ^ 2) ^ b), x);
endfunction
