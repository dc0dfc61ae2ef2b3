## ridelab golden data: MATLAB's psigmf, sigmf(x, [a1 c1]) .* sigmf(x, [a2 c2]). The toolkit's
## own evaluates s1 * 1 / (1 + e2), which rounds differently in the last bit.
function y = psigmf (x, params)
  s1 = 1 ./ (1 + exp (-params(1) .* (x - params(2))));
  s2 = 1 ./ (1 + exp (-params(3) .* (x - params(4))));
  y = s1 .* s2;
endfunction
