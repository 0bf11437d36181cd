model M
  Real x;
  Boolean b;
equation
  x = time;
  b = edge(x);
end M;
