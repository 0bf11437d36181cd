model M
  Real x(start = 1);
  Boolean b = time > 0.5;
equation
  der(x) = -x;
  when b then
    reinit(x, b);
  end when;
end M;
