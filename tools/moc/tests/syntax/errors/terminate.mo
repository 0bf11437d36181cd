model M
  Real x = 1;
equation
  terminate("done");
end M;
