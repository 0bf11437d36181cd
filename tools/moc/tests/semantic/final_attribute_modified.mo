type Angle = Real(final unit = "rad");
model M
  Angle a(unit = "deg") = 10.0;
end M;
