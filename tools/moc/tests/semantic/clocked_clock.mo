model M
  Clock c = Clock(0.1);
  Real x;
equation
  x = time;
end M;
