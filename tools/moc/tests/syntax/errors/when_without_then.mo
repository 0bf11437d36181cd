model M
  discrete Real x;
equation
  when time > 1
    x = 1;
  end when;
end M;
