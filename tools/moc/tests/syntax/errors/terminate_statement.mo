function f
  input Real u;
  output Real y;
algorithm
  y := u;
  terminate("done");
end f;
