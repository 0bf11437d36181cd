function f
  input Real x;
  output Integer y;
algorithm
  y := integer(x);
end f;
model M
  Real x = time;
  Integer y = f(x);
end M;
