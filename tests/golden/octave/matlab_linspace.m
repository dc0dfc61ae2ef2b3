## ridelab golden data: MATLAB's linspace, d1 + ((0:n1) .* (d2 - d1)) ./ n1 with exact ends.
## Octave's own linspace rounds differently in the last bit, which mom/som/lom (tests of
## equality with the maximum) can turn into a different sample. Copied into private/ and
## used in place of linspace by the toolkit copy (see generate).
function y = matlab_linspace (d1, d2, n)
  n1 = n - 1;
  y = d1 + (0:n1) .* (d2 - d1) ./ n1;
  y(1) = d1;
  y(end) = d2;
endfunction
