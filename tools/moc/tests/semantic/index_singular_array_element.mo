model M
  Real x[3];
equation
  for i in 1:2 loop
    x[i] = i * time;
  end for;
  x[1] + x[2] = 3 * time;
end M;
