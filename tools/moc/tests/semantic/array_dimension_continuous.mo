model M
  Real v = time;
  Real x[v];
equation
  x = {1, 2};
end M;
